/** @brief GnssOnly: the baseline solution, each accepted GNSS fix converted to the datum. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>

#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct GnssOnlyParams {
  std::string solution_name = "gnss_only";
  std::string min_fix_status = "single";  ///< weakest fix quality accepted
  double max_velocity_age_s = 0.25;       ///< [s] GNSS velocity attached if at most this old

  template <class V>
  void visit(V& v) {
    v.text("solution_name", solution_name);
    v.choice("min_fix_status", min_fix_status,
             {"single", "sbas", "dgnss", "rtk_float", "rtk_fixed"});
    v.number("max_velocity_age_s", max_velocity_age_s, 0.0, 10.0);
  }
};

/**
 * Publishes one NavSolution per accepted fix: position in the `map` ENU frame (the datum is
 * set from the first accepted fix if the pipeline has none), the fix covariance, and the
 * latest GNSS velocity when recent. Fixes below `min_fix_status` are counted and skipped.
 */
class GnssOnly : public PluginBase {
  DEFINE_MRPT_OBJECT(GnssOnly, ins_ndt_fdie)

 public:
  void initialize(const mrpt::containers::yaml& params, const PipelineContext& context) override;
  HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;

 protected:
  void onGnssFix(const GnssFixEvent& e) override;
  void onGnssVelocity(const GnssVelocityEvent& e) override;

 private:
  GnssOnlyParams params_;
  GnssFixStatus min_status_ = GnssFixStatus::kSingle;
  Datum datum_;
  std::optional<GnssVelocity> last_velocity_;
  size_t fixes_used_ = 0, fixes_below_min_status_ = 0;
};

}  // namespace ins_ndt_fdie
