// Both C++ nodes as nodelets, so that one manager passes clouds without copying them.
#include <memory>
#include <stdexcept>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "andabata_perception/feature_extractor.h"
#include "andabata_perception/scan_assembler.h"

namespace andabata_perception
{

template <class Node>
class NodeNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    try
    {
      impl_.reset(new Node(getNodeHandle(), getPrivateNodeHandle()));
    }
    catch (const std::runtime_error& e)
    {
      NODELET_FATAL("%s", e.what());
      ros::requestShutdown();  // a missing parameter stops the node (here: its manager)
    }
  }
  std::unique_ptr<Node> impl_;
};

using ScanAssemblerNodelet = NodeNodelet<ScanAssembler>;
using FeatureExtractorNodelet = NodeNodelet<FeatureExtractor>;

}  // namespace andabata_perception

PLUGINLIB_EXPORT_CLASS(andabata_perception::ScanAssemblerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(andabata_perception::FeatureExtractorNodelet, nodelet::Nodelet)
