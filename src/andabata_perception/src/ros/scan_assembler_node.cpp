#include <stdexcept>

#include <ros/ros.h>

#include "andabata_perception/scan_assembler.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "scan_assembler");
  try
  {
    andabata_perception::ScanAssembler assembler(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  }
  catch (const std::runtime_error& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
