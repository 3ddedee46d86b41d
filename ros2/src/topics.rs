//! The ROS 2 topic names: the one definition that the MCAP writer, the
//! Foxglove live view and `docs/visualize.md` (tested) use.

/// The link frames of every leg, `tf2_msgs/msg/TFMessage`.
pub const TF: &str = "/tf";
/// The URDF, `std_msgs/msg/String`, once per file and to each new subscriber.
pub const ROBOT_DESCRIPTION: &str = "/robot_description";
/// The root of every leg's topics.
pub const ROOT: &str = "/quadleg";

/// The topics of one leg, `/quadleg/<leg>/…`.
///
/// A leg name that is a ROS name (`[A-Za-z_][A-Za-z0-9_]*`, as `leg0`) gives
/// topics every ROS 2 tool accepts; MCAP readers and Foxglove take any name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LegTopics {
    /// `sensor_msgs/msg/JointState`: q, q̇ and τ.
    pub joint_states: String,
    /// `geometry_msgs/msg/PointStamped`: the foot p = FK(q).
    pub foot: String,
    /// `geometry_msgs/msg/PointStamped`: the desired foot position p_d.
    pub foot_desired: String,
    /// `quadleg_msgs/msg/LegMetrics`: controller, tick, e, gains, metrics.
    pub metrics: String,
}

impl LegTopics {
    pub fn of(leg: &str) -> Self {
        Self {
            joint_states: format!("{ROOT}/{leg}/joint_states"),
            foot: format!("{ROOT}/{leg}/foot"),
            foot_desired: format!("{ROOT}/{leg}/foot_desired"),
            metrics: format!("{ROOT}/{leg}/metrics"),
        }
    }
}

/// The leg name the study's recordings use: each of its files holds one run of
/// one leg, on the topics a live single-leg run has.
pub const STUDY_LEG: &str = "leg0";
