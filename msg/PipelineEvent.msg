# One event of a plugin run by a nodelet of the split deployment (one nodelet per plugin kind),
# for the plugins that observe it in the other nodelets, or a progress mark of the sender's
# nodelet (see include/ins_ndt_fdie/pipeline_part.h). Exchanged within the nodelet manager.
Header header                  # stamp: the event's time (the mark's: its cause's); frame: map
string plugin                  # the plugin instance that published it (a mark: whose topic)
# The input whose cascade the event belongs to (the order the offline runner delivers inputs
# in): stamp [s] and stream; after the inputs the stamp is +inf and the stream "" (end of the
# inputs) or "end_of_data/NNNN" (the end of data of the pipeline file's plugin NNNN).
float64 cause_stamp
string cause_stream
uint32[] path                  # the event's place in the cascade (observer, count, ...)
bool finishing                 # the sender's inputs have ended
uint32 generation              # the sender's restarts after time jumps back in the inputs
bool datum_known               # the pipeline's datum (shared by every plugin), once set
float64 datum_latitude_deg
float64 datum_longitude_deg
float64 datum_height_m
float64 stamp_s                # the event's time, exactly (header.stamp is rounded to ns)
uint8 KIND_MARK=0
uint8 KIND_NAV_STATE=1
uint8 KIND_NAV_SOLUTION=2      # in nav_state: source = the solution's name
uint8 KIND_SCAN_MATCH=3
uint8 KIND_FDIE_DECISION=4
uint8 KIND_INTEGRITY=5
uint8 KIND_REGISTERED_SCAN=6   # a map plugin's inserted scan
uint8 KIND_GNSS_LOCKOUT=7      # a filter's GNSS lock-out started or ended (source: plugin)
uint8 kind
bool has_velocity              # NAV_SOLUTION
bool has_attitude              # NAV_SOLUTION
NavState[] nav_state           # one for NAV_STATE and NAV_SOLUTION, else none
ScanMatch[] scan_match         # one for SCAN_MATCH
# SCAN_MATCH (and REGISTERED_SCAN: body_in_map): its poses bit for bit, [R | t] row major (12 each): the message's quaternions
# lose the rotation's last bits, which the NDT's voxel filter can turn into centimetres.
float64[] body_in_map
float64[] prior_body_in_map
FdieDecision[] fdie_decision   # one for FDIE_DECISION
IntegrityStatus[] integrity    # one for INTEGRITY
# REGISTERED_SCAN: the points x y z (float32, 3 per point) in the map frame `map_frame`,
# placed at body_in_map by the solution `map_solution`
string map_solution
string map_frame
float32[] map_points
bool lockout_started           # GNSS_LOCKOUT: true started, false ended
string lockout_kind            # GNSS_LOCKOUT: gnss_position | gnss_horizontal | gnss_vertical
