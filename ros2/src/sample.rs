//! One telemetry record ([`Telemetry`], the contract's one sample type) as its
//! ROS 2 messages, CDR-encoded.

use quadleg_leg::Leg;
use quadleg_msgs::Telemetry;

use crate::cdr::Cdr;
use crate::frames::{self, BASE, JOINTS, LINKS};
use crate::topics::LegTopics;

/// Which of a sample's messages goes on which topic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topic {
    JointStates,
    Foot,
    FootDesired,
    Metrics,
    Tf,
}

impl Topic {
    /// Every message of a sample, in the order [`Encoder::encode`] writes them.
    pub const ALL: [Topic; 5] = [
        Topic::JointStates,
        Topic::Foot,
        Topic::FootDesired,
        Topic::Metrics,
        Topic::Tf,
    ];

    /// The topic's name for `topics`' leg.
    pub fn name(self, topics: &LegTopics) -> &str {
        match self {
            Topic::JointStates => &topics.joint_states,
            Topic::Foot => &topics.foot,
            Topic::FootDesired => &topics.foot_desired,
            Topic::Metrics => &topics.metrics,
            Topic::Tf => crate::topics::TF,
        }
    }

    pub fn message_type(self) -> &'static crate::schema::MessageType {
        use crate::schema::*;
        match self {
            Topic::JointStates => &JOINT_STATE,
            Topic::Foot | Topic::FootDesired => &POINT_STAMPED,
            Topic::Metrics => &LEG_METRICS,
            Topic::Tf => &TF_MESSAGE,
        }
    }
}

/// Encodes samples into their messages, reusing its buffers: after the first
/// sample it allocates nothing.
pub struct Encoder {
    leg: Leg,
    /// The TF frame ids: the URDF's link names with the prefix.
    frames: [String; LINKS.len()],
    bufs: [Vec<u8>; Topic::ALL.len()],
}

impl Encoder {
    /// An encoder whose `/tf` frames are the URDF's links of the nominal leg,
    /// named `<frame_prefix><link>` (an empty prefix: the URDF's names).
    pub fn new(frame_prefix: &str) -> Self {
        Self {
            leg: Leg::default(),
            frames: LINKS.map(|l| format!("{frame_prefix}{l}")),
            bufs: Default::default(),
        }
    }

    /// The frame of p and p_d: the base link, with the prefix.
    pub fn base_frame(&self) -> &str {
        &self.frames[0]
    }

    /// The messages of `s`, stamped `stamp_ns`, in the order of [`Topic::ALL`].
    pub fn encode(&mut self, s: &Telemetry, stamp_ns: u64) -> [(Topic, &[u8]); 5] {
        let [js, foot, foot_d, metrics, tf] = &mut self.bufs;
        let base = &self.frames[0];
        debug_assert_eq!(LINKS[0], BASE);

        // sensor_msgs/msg/JointState: q, q̇, τ by joint name.
        let mut c = Cdr::new(js);
        c.header(stamp_ns, "");
        c.string_seq(&JOINTS);
        c.f64_seq(&s.q);
        c.f64_seq(&s.qd);
        c.f64_seq(&s.tau);

        // geometry_msgs/msg/PointStamped: p and p_d in {0}.
        for (buf, p) in [(foot, &s.p), (foot_d, &s.p_d)] {
            let mut c = Cdr::new(buf);
            c.header(stamp_ns, base);
            c.f64_array(p);
        }

        // quadleg_msgs/msg/LegMetrics.
        let mut c = Cdr::new(metrics);
        c.header(stamp_ns, base);
        // The message's controller is a uint8; a code beyond it is no controller (0).
        c.u8(u8::try_from(s.controller).unwrap_or(0));
        c.u64(s.seq);
        c.u64(s.tick);
        c.f64(s.t);
        for v in [&s.e, &s.kp, &s.kd, &s.rmse] {
            c.f64_array(v);
        }
        c.f64(s.rmse_norm);
        c.f64(s.energy);

        // tf2_msgs/msg/TFMessage: every link frame at q.
        let transforms = frames::link_transforms(&self.leg, &s.q);
        let mut c = Cdr::new(tf);
        c.count(transforms.len());
        for t in &transforms {
            c.header(stamp_ns, &self.frames[t.parent]);
            c.string(&self.frames[t.child]);
            c.f64_array(&t.translation);
            c.f64_array(&t.rotation);
        }

        let [js, foot, foot_d, metrics, tf] = &self.bufs;
        [
            (Topic::JointStates, js.as_slice()),
            (Topic::Foot, foot.as_slice()),
            (Topic::FootDesired, foot_d.as_slice()),
            (Topic::Metrics, metrics.as_slice()),
            (Topic::Tf, tf.as_slice()),
        ]
    }
}

/// `std_msgs/msg/String` holding `text`: the `/robot_description` message.
pub fn string_message(text: &str) -> Vec<u8> {
    let mut buf = Vec::with_capacity(text.len() + 12);
    Cdr::new(&mut buf).string(text);
    buf
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_of_one_sample() {
        let s = Telemetry {
            controller: 3,
            seq: 7,
            tick: 8,
            t: 0.008,
            q: [0.1, -2.9, 1.2],
            tau: [1.0, 2.0, 3.0],
            p: [-0.6, 0.12, 0.05],
            ..Telemetry::default()
        };
        let mut enc = Encoder::new("");
        let msgs = enc.encode(&s, 8_000_000);
        let order: Vec<Topic> = msgs.iter().map(|m| m.0).collect();
        assert_eq!(order, Topic::ALL);
        let foot = msgs[1].1;
        // header 4 | sec 0 | nanosec 8e6 | frame "base_link" (len 10) | pad 2 | x y z
        assert_eq!(foot.len(), 4 + 4 + 4 + 4 + 10 + 2 + 24);
        assert_eq!(&foot[8..12], &8_000_000u32.to_le_bytes());
        assert_eq!(&foot[16..26], b"base_link\0");
        assert_eq!(&foot[28..36], &(-0.6f64).to_le_bytes());
        // Metrics: controller right after the header's frame id, then seq 8-aligned.
        let m = msgs[3].1;
        assert_eq!(m[26], 3);
        assert_eq!(&m[28..36], &7u64.to_le_bytes());
        // Encoding again reuses the buffers.
        let before = enc.bufs.iter().map(|b| b.as_ptr()).collect::<Vec<_>>();
        enc.encode(&s, 9_000_000);
        assert_eq!(
            before,
            enc.bufs.iter().map(|b| b.as_ptr()).collect::<Vec<_>>()
        );
    }

    #[test]
    fn a_frame_prefix_names_every_frame() {
        let mut enc = Encoder::new("leg1/");
        let msgs = enc.encode(&Telemetry::default(), 0);
        let tf = msgs[4].1;
        let text = String::from_utf8_lossy(tf);
        for l in LINKS {
            assert!(text.contains(&format!("leg1/{l}\0")), "{l}");
        }
        assert_eq!(enc.base_frame(), "leg1/base_link");
    }
}
