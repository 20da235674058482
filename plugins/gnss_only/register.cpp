/** @brief Registers the classes of the gnss_only module with MRPT's class factory. */
#include <mrpt/core/initializer.h>

#include "gnss_only.h"

MRPT_INITIALIZER(register_ins_ndt_fdie_gnss_only) {
  using namespace ins_ndt_fdie;
  mrpt::rtti::registerClass(CLASS_ID(GnssOnly));
}
