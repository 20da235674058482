# The FDIE arbitrator's decision for one scan: the odometry FDE's choice and, when the mapping
# FDI ran, its branch per channel.
Header header                        # stamp: the scan time; frame_id: the map frame
string CHOICE_INS_GNSS=ins_gnss
string CHOICE_INS_GNSS_LIDAR=ins_gnss_lidar
string CHOICE_NONE=none
string choice                        # the chosen solution
string reason                        # ndt_consistent | ndt_unhealthy | mahalanobis_test_failed | ...
string detail
string ndt_health
string ins_health
bool test_performed
float64 test_statistic               # D^2 of the 6-DoF consistency test
float64 test_threshold
int32 test_dof
float64[6] difference                # NDT - INS: [position (m), rotation (rad)], map axes
NavState solution                    # the chosen state
IntegrityStatus integrity
bool mapping_fdi                     # false: the channels below were not evaluated
FdiChannel height
FdiChannel roll
