/** @brief Geodesy and attitude conventions: known values and round trips (< 1 mm). */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/attitude.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/geodesy.h>

#include <cstdio>
#include <fstream>

using namespace ins_ndt_fdie;

TEST(Geodesy, EcefOfKnownPoints) {
  // On the equator at the prime meridian, ECEF x is the WGS84 semi-major axis.
  const Eigen::Vector3d e0 = geodeticToEcef({0.0, 0.0, 0.0});
  EXPECT_NEAR(e0.x(), 6378137.0, 1e-6);
  EXPECT_NEAR(e0.y(), 0.0, 1e-6);
  // At the north pole, z is the semi-minor axis b = a (1 - f).
  const Eigen::Vector3d pole = geodeticToEcef({90.0, 0.0, 100.0});
  EXPECT_NEAR(pole.z(), 6356752.314245 + 100.0, 1e-5);
}

TEST(Geodesy, GeodeticEcefRoundTripBelowOneMillimetre) {
  for (const Geodetic& g : {Geodetic{22.3012, 114.1790, 3.5}, Geodetic{37.721, -122.4723, 31.6},
                            Geodetic{-33.9, 151.2, 1200.0}, Geodetic{89.9, 10.0, -20.0}}) {
    const Geodetic back = ecefToGeodetic(geodeticToEcef(g));
    const Eigen::Vector3d d = enuDifference(g, back);
    EXPECT_LT(d.norm(), 1e-3);
  }
}

TEST(Geodesy, DatumEnuRoundTripAndAxes) {
  const Geodetic origin{22.3012, 114.1790, 3.5};
  const Datum datum = Datum::fromOrigin(origin);
  EXPECT_LT(datum.toEnu(origin).norm(), 1e-9);
  // 0.001 deg of latitude is about 110.7 m north.
  const Eigen::Vector3d north =
      datum.toEnu({origin.latitude_deg + 0.001, origin.longitude_deg, 3.5});
  EXPECT_NEAR(north.y(), 110.76, 0.05);
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  for (const Eigen::Vector3d enu :
       {Eigen::Vector3d(1500, -800, 12), Eigen::Vector3d(-3e3, 2e3, -5)}) {
    const Eigen::Vector3d back = datum.toEnu(datum.toGeodetic(enu));
    EXPECT_LT((back - enu).norm(), 1e-3);
  }
}

TEST(Geodesy, EnuDifferenceMatchesDatumNearOrigin) {
  const Geodetic a{37.721, -122.4723, 31.6};
  const Datum datum = Datum::fromOrigin(a);
  const Geodetic b = datum.toGeodetic({120.0, -45.0, 3.0});
  EXPECT_LT((enuDifference(a, b) - Eigen::Vector3d(120.0, -45.0, 3.0)).norm(), 1e-6);
}

TEST(Geodesy, DatumIsSharedAndSetOnce) {
  Datum datum;
  Datum copy = datum;
  EXPECT_FALSE(copy.isSet());
  EXPECT_THROW(copy.toEnu({0, 0, 0}), std::logic_error);
  EXPECT_TRUE(datum.setIfUnset({10, 20, 30}));
  EXPECT_TRUE(copy.isSet());
  EXPECT_FALSE(copy.setIfUnset({11, 21, 31}));
  EXPECT_DOUBLE_EQ(copy.origin().latitude_deg, 10.0);
}

TEST(Geodesy, DatumFromFileAndItsErrors) {
  const std::string path = ::testing::TempDir() + "/map_origin_test.yaml";
  std::ofstream(path) << "latitude_deg: 22.5\nlongitude_deg: 114.25\nheight_m: 4.0\n";
  const Datum d = Datum::fromFile(path);
  EXPECT_DOUBLE_EQ(d.origin().longitude_deg, 114.25);
  std::ofstream(path) << "latitude_deg: 122.5\nlongitude_deg: 114.25\nheight_m: 4.0\n";
  EXPECT_THROW(Datum::fromFile(path), ConfigError);
  std::ofstream(path) << "latitude_deg: 22.5\nheight_m: 4.0\n";
  EXPECT_THROW(Datum::fromFile(path), ConfigError);
  const Datum shipped =
      Datum::fromFile(std::string(INS_NDT_FDIE_SOURCE_DIR) + "/maps/map_origin.yaml");
  EXPECT_TRUE(shipped.isSet());
}

TEST(Attitude, HeadingConventions) {
  // Heading 90 deg (east): the body x axis (forward) points east in ENU.
  const Eigen::Quaterniond q = enuFluFromEulerNed({0.0, 0.0, 90.0});
  EXPECT_LT((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // Heading 0 (north): forward is ENU y; the body y (left) points west.
  const Eigen::Quaterniond n = enuFluFromEulerNed({0.0, 0.0, 0.0});
  EXPECT_LT((n * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((n * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // Positive pitch (nose up, FRD/NED) raises the forward axis.
  const Eigen::Quaterniond up = enuFluFromEulerNed({0.0, 10.0, 0.0});
  EXPECT_GT((up * Eigen::Vector3d::UnitX()).z(), 0.17);
  // Positive roll (right wing down) lowers the body's right side: FLU -y gets negative z.
  const Eigen::Quaterniond roll = enuFluFromEulerNed({10.0, 0.0, 0.0});
  EXPECT_LT((roll * -Eigen::Vector3d::UnitY()).z(), -0.17);
}

TEST(Attitude, EulerRoundTrip) {
  for (const EulerNedDeg& e : {EulerNedDeg{1.7, -4.3, 1.4}, EulerNedDeg{-12.0, 8.0, 227.5},
                               EulerNedDeg{0.0, 0.0, 359.9}}) {
    const EulerNedDeg back = eulerNedFromEnuFlu(enuFluFromEulerNed(e));
    EXPECT_NEAR(back.roll_deg, e.roll_deg, 1e-9);
    EXPECT_NEAR(back.pitch_deg, e.pitch_deg, 1e-9);
    EXPECT_NEAR(wrapDeg180(back.heading_deg - e.heading_deg), 0.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(wrapDeg180(190.0), -170.0);
  EXPECT_DOUBLE_EQ(wrapDeg180(-180.0), 180.0);
}
