/** @brief The split deployment's INS/GNSS filter nodelet: hosts the pipeline's navigation filters
 * (InsGnssFilter, GnssOnly) (part_nodelet.h). */
#include "part_nodelet.h"

#include <pluginlib/class_list_macros.hpp>

namespace ins_ndt_fdie::ros_host {

class InsGnssFilterNodelet : public PartNodelet {
 protected:
  PluginKind kind() const override {
    return {"INS/GNSS filter", {"ins_ndt_fdie::InsGnssFilter", "ins_ndt_fdie::GnssOnly"}};
  }
};

}  // namespace ins_ndt_fdie::ros_host

PLUGINLIB_EXPORT_CLASS(ins_ndt_fdie::ros_host::InsGnssFilterNodelet, nodelet::Nodelet)
