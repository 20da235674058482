/**
 * @brief A split deployment's PartMessage (pipeline_part.h) <-> ins_ndt_fdie/PipelineEvent,
 * lossless for what the plugins read (the stamps are carried exactly besides the header's).
 */
#pragma once

#include "conversions.h"

#include <ins_ndt_fdie/pipeline_part.h>

namespace ins_ndt_fdie::ros_conversions {

/** Throws std::invalid_argument for an event type that has no message kind. */
ins_ndt_fdie_msgs::PipelineEvent toRos(const PartMessage& m, const Frames& frames);
/** Throws std::invalid_argument for an unknown kind or a kind without its payload. */
PartMessage fromRos(const ins_ndt_fdie_msgs::PipelineEvent& m);

}  // namespace ins_ndt_fdie::ros_conversions
