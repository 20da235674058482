/** @brief INS/GNSS core: the adaptive GNSS noise scale of the first epochs (bootstrap rule). */
#include "ins_gnss_core.h"

namespace ins_ndt_fdie::ins {

double InsGnssCore::noiseScaleFor(const NoiseScaleEstimator& estimator, const Measurement& m,
                                  const Measurement::Noise& predicted_hpht) const {
  // Before min_epochs epochs the estimator knows nothing and returns 1: an overconfident
  // receiver's first fixes would be fused as it reports them (UrbanNav HK: the first DGPS fix,
  // 4.4 m off, with its 7 cm sigma) and the filter would keep that error until the scale has
  // grown. With own_epoch those epochs are judged by their own innovation as well.
  if (params_.gnss_noise_scale.bootstrap == "own_epoch" &&
      static_cast<int>(estimator.epochs()) < params_.gnss_noise_scale.min_epochs)
    return estimator.scaleIncluding(m.innovation, predicted_hpht, m.noise_covariance);
  return estimator.scale();
}

}  // namespace ins_ndt_fdie::ins
