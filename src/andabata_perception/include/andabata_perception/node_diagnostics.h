#pragma once

#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

namespace andabata_perception
{
/// The /diagnostics updater of the C++ nodes (as andabata_msgs.node_diagnostics for Python).
/// diagnostic_updater::Updater::update() waits for the ROS time of its next update, which the
/// clock jumping back (a bag played with --loop) puts out of reach: this one then updates at once.
class NodeDiagnostics : public diagnostic_updater::Updater
{
public:
  NodeDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, const std::string& node_name)
    : diagnostic_updater::Updater(nh, pnh, node_name)
  {
    setHardwareID("andabata");
  }

  /// Publishes every ~diagnostic_period (1 s) of ROS time; call it more often than that.
  void update()
  {
    const ros::Time now = ros::Time::now();
    if (now < last_update_)
      force_update();
    else
      diagnostic_updater::Updater::update();
    last_update_ = now;
  }

private:
  ros::Time last_update_;
};
}  // namespace andabata_perception
