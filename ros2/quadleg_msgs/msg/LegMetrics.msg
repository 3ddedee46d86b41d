# One leg's controller at one control tick: which controller, where the tick is,
# the tracking error, the gains and the running metrics (docs/visualize.md).
# The joint angles, rates and torques are on the leg's sensor_msgs/msg/JointState,
# the foot and its target on geometry_msgs/msg/PointStamped.

std_msgs/Header header

uint8 SMC=1
uint8 TJ=2
uint8 ATJ=3
# SMC, TJ or ATJ.
uint8 controller

# The sample's number from 0 for this controller instance: a gap is a lost sample.
uint64 seq
# The control tick k, and the run's time t_k = k T in seconds.
uint64 tick
float64 t

# e = p_d - p in the base frame, m.
float64[3] e
# The gains used at this tick, N/m and N s/m, per axis.
float64[3] kp
float64[3] kd

# The running RMSE per axis and its norm, m, and the control energy so far, J.
float64[3] rmse
float64 rmse_norm
float64 energy
