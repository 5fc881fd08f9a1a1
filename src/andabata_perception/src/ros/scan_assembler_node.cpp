#include <stdexcept>

#include <ros/ros.h>

#include "andabata_perception/scan_assembler.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "scan_assembler");
  // Handles outside the try: the last one to go shuts roscpp down, and its console with it,
  // so a message logged after that (the missing parameter) would never be printed.
  ros::NodeHandle nh, pnh("~");
  try
  {
    andabata_perception::ScanAssembler assembler(nh, pnh);
    ros::spin();
  }
  catch (const std::runtime_error& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
