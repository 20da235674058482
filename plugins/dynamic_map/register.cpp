/** @brief Registers the dynamic_map module's classes with MRPT's RTTI. */
#include "dynamic_map.h"

#include <mrpt/core/initializer.h>

MRPT_INITIALIZER(register_ins_ndt_fdie_dynamic_map) {
  mrpt::rtti::registerClass(CLASS_ID(ins_ndt_fdie::DynamicMap));
}
