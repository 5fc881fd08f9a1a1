// Parameters of the C++ nodes: every value lives in config/perception.yaml, so a missing or bad
// one stops the node (or nodelet manager) with a message naming it, as the ETH template's
// readParameters does.
#pragma once

#include <stdexcept>
#include <string>

#include <ros/node_handle.h>

namespace andabata_perception
{

/// A missing or invalid parameter; what() names the node, the parameter and the rule.
class ParameterError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The private parameter `name` of `node`; ParameterError when it is not set.
template <typename T>
T requiredParam(const ros::NodeHandle& pnh, const std::string& node, const std::string& name)
{
  T value;
  if (!pnh.getParam(name, value))
    throw ParameterError(node + ": parameter '" + pnh.resolveName(name) +
                         "' not set (load config/perception.yaml)");
  return value;
}

}  // namespace andabata_perception
