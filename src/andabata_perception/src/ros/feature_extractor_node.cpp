#include <ros/ros.h>

#include "andabata_perception/feature_extractor.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "feature_extractor");
  try
  {
    andabata_perception::FeatureExtractor extractor(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  }
  catch (const std::exception& e)
  {
    return 1;
  }
  return 0;
}
