# The FDIE arbitrator's decision for one scan: the odometry FDE's choice and the mapping FDI's
# branch per channel (height, roll) of the pose the scan entered the map at.
Header header                        # stamp: the scan time; frame_id: the map frame
string solution                      # the solution the decision was published as (e.g. ndt_fde)
string CHOICE_INS_GNSS=ins_gnss
string CHOICE_INS_GNSS_LIDAR=ins_gnss_lidar
string CHOICE_NONE=none
string choice                        # the chosen solution
string reason                        # ndt_consistent | ndt_unhealthy | mahalanobis_test_failed | ...
string detail                        # the numbers behind the reason
string ndt_health                    # ok | not_converged:<reason> | low_nvtl | ...
bool test_performed
float64 test_statistic               # D^2 of the consistency test
float64 test_threshold
int32 test_dof
string fdi_height_branch             # kept | prior | average | none (no FDI in the pipeline)
string fdi_roll_branch
bool fed_back                        # the registration was published for the filter to fuse
