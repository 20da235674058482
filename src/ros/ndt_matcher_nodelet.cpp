/** @brief The split deployment's NDT matcher nodelet: hosts the pipeline's scan matchers
 * (NdtMatcher) (part_nodelet.h). */
#include "part_nodelet.h"

#include <pluginlib/class_list_macros.hpp>

namespace ins_ndt_fdie::ros_host {

class NdtMatcherNodelet : public PartNodelet {
 protected:
  PluginKind kind() const override { return {"NDT matcher", {"ins_ndt_fdie::NdtMatcher"}}; }
};

}  // namespace ins_ndt_fdie::ros_host

PLUGINLIB_EXPORT_CLASS(ins_ndt_fdie::ros_host::NdtMatcherNodelet, nodelet::Nodelet)
