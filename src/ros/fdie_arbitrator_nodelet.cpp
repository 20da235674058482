/** @brief The split deployment's FDIE arbitrator nodelet: hosts the pipeline's arbitrators and
 * integrity monitors (FdieArbitrator, IntegrityMonitor) (part_nodelet.h). */
#include "part_nodelet.h"

#include <pluginlib/class_list_macros.hpp>

namespace ins_ndt_fdie::ros_host {

class FdieArbitratorNodelet : public PartNodelet {
 protected:
  PluginKind kind() const override {
    return {"FDIE arbitrator", {"ins_ndt_fdie::FdieArbitrator", "ins_ndt_fdie::IntegrityMonitor"}};
  }
};

}  // namespace ins_ndt_fdie::ros_host

PLUGINLIB_EXPORT_CLASS(ins_ndt_fdie::ros_host::FdieArbitratorNodelet, nodelet::Nodelet)
