/** @brief The split deployment's dynamic map nodelet: hosts the pipeline's dynamic maps
 * (DynamicMap) (part_nodelet.h). */
#include "part_nodelet.h"

#include <pluginlib/class_list_macros.hpp>

namespace ins_ndt_fdie::ros_host {

class DynamicMapNodelet : public PartNodelet {
 protected:
  PluginKind kind() const override { return {"dynamic map", {"ins_ndt_fdie::DynamicMap"}}; }
};

}  // namespace ins_ndt_fdie::ros_host

PLUGINLIB_EXPORT_CLASS(ins_ndt_fdie::ros_host::DynamicMapNodelet, nodelet::Nodelet)
