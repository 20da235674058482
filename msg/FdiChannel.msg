# The mapping FDI's decision on one channel (height in m, roll in rad) of one scan.
uint8 BRANCH_KEPT=0                  # within threshold
uint8 BRANCH_REPLACED_BY_PRIOR=1     # NDT beyond threshold, prior within: the prior's value
uint8 BRANCH_AVERAGED=2              # both beyond: average +- compensation
uint8 BRANCH_REJECTED=3              # input unusable: nothing decided
uint8 branch
string reason
string detail
float64 reference                    # last accepted value
float64 ndt_value
float64 prior_value
float64 output_value
float64 ndt_change
float64 prior_change
float64 average
