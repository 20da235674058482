/** @brief Robust covariance matching: the scale of an overconfident reported R. */
#pragma once

#include "error_state_ekf.h"

#include <deque>
#include <string>

namespace ins_ndt_fdie::ins {

struct NoiseScaleParams {
  int window_epochs = 30;  ///< innovations kept (the most recent)
  int min_epochs = 5;      ///< fewer: scale 1 (the reported covariance as it is)
  double max_scale = 1e4;  ///< bound of the variance scale (100x in sigma)
  /** "all": every innovation is an epoch; "gate_passed": only those the chi² test let through
   *  (a run of NLOS fixes then cannot inflate R into admitting itself); the target median is
   *  then that of chi² truncated at the gate. */
  std::string learn_from = "all";
  /** Until min_epochs epochs are learnt: "receiver": R as reported (scale 1); "own_epoch":
   *  each epoch's scale includes its own innovation (an overconfident receiver's first fix
   *  is then fused with the weight its innovation justifies, not as a centimetre truth). */
  std::string bootstrap = "receiver";
};

/**
 * Receivers often report covariances far below their real errors (a NavSatFix covariance is
 * typically (HDOP x a nominal per-quality error)², 7 cm for a DGPS fix in an urban canyon
 * whose errors are metres). Then the chi² gate rejects nearly every fix, and without a gate
 * the filter follows every jump. This estimates the variance scale s >= 1 of the reported R
 * for which the recent innovations are consistent: the median over the window of
 * nu^T (H P H^T + s R)^-1 nu equals the median of chi²(dim) (covariance matching, e.g.
 * Mohamed & Schwarz 1999, with the median instead of the mean so that up to half of the
 * window may be faults without inflating R). s is found by bisection in log s (the NIS of
 * each epoch decreases monotonically in s).
 */
class NoiseScaleEstimator {
 public:
  explicit NoiseScaleEstimator(const NoiseScaleParams& params = {});

  /** Adds one epoch: its innovation, predicted H P H^T and reported R (same dimension).
   *  gate_probability: the chi² probability of the test the epoch passed (1: not tested);
   *  the window's NIS then follow chi² truncated there. */
  void add(const Measurement::Vector& innovation, const Measurement::Noise& predicted_hpht,
           const Measurement::Noise& reported_r, double gate_probability = 1.0);
  /** The current variance scale (1 with fewer than min_epochs epochs). */
  double scale() const { return scale_; }
  /** The scale the window would give with this epoch added, whatever min_epochs (the window
   *  itself is not changed): for the first epochs, whose R nothing but their own innovation
   *  can judge yet. */
  double scaleIncluding(const Measurement::Vector& innovation,
                        const Measurement::Noise& predicted_hpht,
                        const Measurement::Noise& reported_r) const;
  size_t epochs() const { return window_.size(); }
  void reset();

 private:
  struct Epoch {
    Measurement::Vector innovation;
    Measurement::Noise hpht, r;
  };
  /** Median over the window of the NIS with R scaled by s. */
  double medianNis(double s) const;
  double solve() const;

  NoiseScaleParams params_;
  std::deque<Epoch> window_;
  double scale_ = 1.0;
  double gate_probability_ = 1.0;
};

}  // namespace ins_ndt_fdie::ins
