/** @brief Relative pose measurements between clones (see relative_pose_model.h). */
#include "relative_pose_model.h"

#include "measurement_models.h"

namespace ins_ndt_fdie::ins {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/** FLU <-> FRD (its own inverse). */
const Eigen::Matrix3d& fluFrd() {
  static const Eigen::Matrix3d flip = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return flip;
}

GeodeticRad positionOf(const InsState& s) { return {s.latitude_rad, s.longitude_rad, s.height_m}; }

}  // namespace

RelativePose relativePoseFromMap(const Eigen::Isometry3d& from_body_in_map,
                                 const Eigen::Isometry3d& to_body_in_map,
                                 const Eigen::Matrix<double, 6, 6>& to_covariance_map) {
  const Eigen::Matrix3d from_rotation_t = from_body_in_map.linear().transpose();
  RelativePose r;
  r.translation_frd_m =
      fluFrd() * from_rotation_t * (to_body_in_map.translation() - from_body_in_map.translation());
  r.rotation_frd = fluFrd() * from_rotation_t * to_body_in_map.linear() * fluFrd();
  Eigen::Matrix<double, 6, 6> rotate = Eigen::Matrix<double, 6, 6>::Zero();
  rotate.topLeftCorner<3, 3>() = fluFrd() * from_rotation_t;
  rotate.bottomRightCorner<3, 3>() = fluFrd() * from_rotation_t;
  r.covariance = rotate * to_covariance_map * rotate.transpose();
  r.covariance = 0.5 * (r.covariance + r.covariance.transpose());
  return r;
}

CloneMeasurement relativePoseMeasurement(const PoseClones& clones, int from, int to,
                                         const RelativePose& measured) {
  const InsState& a = clones.clones().at(from).nominal;
  const InsState& b = clones.clones().at(to).nominal;
  const Eigen::Matrix3d c_a = a.q_ned_from_frd.toRotationMatrix();
  const Eigen::Matrix3d c_a_t = c_a.transpose();
  const Eigen::Matrix3d c_b = b.q_ned_from_frd.toRotationMatrix();
  const Eigen::Vector3d d = nedDifference_m(positionOf(a), positionOf(b));

  CloneMeasurement m;
  m.innovation.resize(6);
  m.innovation.head<3>() = measured.translation_frd_m - c_a_t * d;
  m.innovation.tail<3>() = rotationVectorFromQuaternion(
      Eigen::Quaterniond(measured.rotation_frd * (c_a_t * c_b).transpose()).normalized());
  m.jacobian = Eigen::MatrixXd::Zero(6, kCloneDim * static_cast<int>(clones.size()));
  const int i = kCloneDim * from, j = kCloneDim * to;
  m.jacobian.block<3, 3>(0, i) = -c_a_t;
  m.jacobian.block<3, 3>(0, i + 3) = c_a_t * skew(d);
  m.jacobian.block<3, 3>(0, j) = c_a_t;
  // nu_rot = Log(Exp(nu) Exp(-psi)) for a clone rotation error psi: exact for large innovations.
  const Eigen::Matrix3d log_jacobian = inverseRightJacobianSo3(m.innovation.tail<3>());
  m.jacobian.block<3, 3>(3, i + 3) = -log_jacobian * c_a_t;
  m.jacobian.block<3, 3>(3, j + 3) = log_jacobian * c_a_t;
  m.noise = measured.covariance;
  return m;
}

}  // namespace ins_ndt_fdie::ins
