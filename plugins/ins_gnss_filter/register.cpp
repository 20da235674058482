/** @brief Registers the classes of the ins_gnss_filter module with MRPT's class factory. */
#include <mrpt/core/initializer.h>

#include "ins_gnss_filter.h"

MRPT_INITIALIZER(register_ins_ndt_fdie_ins_gnss_filter) {
  using namespace ins_ndt_fdie;
  mrpt::rtti::registerClass(CLASS_ID(InsGnssFilter));
}
