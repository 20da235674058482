/** @brief Registers the classes of the integrity_monitor module with MRPT's class factory. */
#include <mrpt/core/initializer.h>

#include "integrity_monitor.h"

MRPT_INITIALIZER(register_ins_ndt_fdie_integrity_monitor) {
  using namespace ins_ndt_fdie;
  mrpt::rtti::registerClass(CLASS_ID(IntegrityMonitor));
}
