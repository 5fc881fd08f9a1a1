// Both C++ nodes as nodelets, so that one manager passes clouds without copying them.
#include <memory>
#include <stdexcept>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "andabata_perception/feature_extractor.h"
#include "andabata_perception/scan_assembler.h"

namespace andabata_perception
{

class ScanAssemblerNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    try
    {
      impl_.reset(new ScanAssembler(getNodeHandle(), getPrivateNodeHandle()));
    }
    catch (const std::runtime_error& e)
    {
      NODELET_FATAL("%s", e.what());
      ros::requestShutdown();  // a missing parameter stops the node (here: its manager)
    }
  }
  std::unique_ptr<ScanAssembler> impl_;
};

class FeatureExtractorNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    impl_.reset(new FeatureExtractor(getNodeHandle(), getPrivateNodeHandle()));
  }
  std::unique_ptr<FeatureExtractor> impl_;
};

}  // namespace andabata_perception

PLUGINLIB_EXPORT_CLASS(andabata_perception::ScanAssemblerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(andabata_perception::FeatureExtractorNodelet, nodelet::Nodelet)
