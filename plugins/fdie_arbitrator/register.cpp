/** @brief Registers the classes of the fdie_arbitrator module with MRPT's class factory. */
#include <mrpt/core/initializer.h>

#include "fdie_arbitrator.h"

MRPT_INITIALIZER(register_ins_ndt_fdie_fdie_arbitrator) {
  using namespace ins_ndt_fdie;
  mrpt::rtti::registerClass(CLASS_ID(FdieArbitrator));
}
