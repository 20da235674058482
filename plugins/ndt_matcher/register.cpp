/** @brief Registers the classes of the ndt_matcher module with MRPT's class factory. */
#include <mrpt/core/initializer.h>

#include "ndt_matcher.h"

MRPT_INITIALIZER(register_ins_ndt_fdie_ndt_matcher) {
  using namespace ins_ndt_fdie;
  mrpt::rtti::registerClass(CLASS_ID(NdtMatcher));
}
