#include <ros/ros.h>

#include "andabata_perception/scan_assembler.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "scan_assembler");
  andabata_perception::ScanAssembler assembler(ros::NodeHandle(), ros::NodeHandle("~"));
  ros::spin();
  return 0;
}
