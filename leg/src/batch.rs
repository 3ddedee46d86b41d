//! Four plants in lock-step, each lane the bits of a [`Plant`] of its own.
//!
//! A map or a study has thousands of independent runs, while one run's
//! dynamics evaluations are a serial chain: a core mostly waits. Four runs side
//! by side fill its vector width. The kernel is the scalar plant's own generic
//! code ([`rk4_lanes`]): in AVX2 registers where the CPU has them (chosen at
//! run time), else lane by lane in `f64`. Both give the scalar plant's bits.

use crate::Vec3;
use crate::dynamics::{NOT_DEFINITE, Params};
use crate::error::Error;
use crate::integrate::{NOT_FINITE, Plant, State, rk4_lanes};
use crate::lanes::Lanes4;

/// Which compilation of the kernel runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// 256-bit AVX2 registers: four lanes per instruction.
    Avx2,
    /// Any CPU: the lanes one after another, in `f64`.
    Portable,
}

impl Kernel {
    /// AVX2 where this CPU has it, the portable kernel elsewhere.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Self::Avx2;
        }
        Self::Portable
    }
}

/// The lanes of a batch of plants.
pub const LANES: usize = 4;

/// Up to four plants with the same number of substeps, stepping together.
#[derive(Clone, Debug)]
pub struct Batch {
    plants: [Plant; LANES],
    params: [Params; LANES],
    substeps: u32,
    kernel: Kernel,
}

impl Batch {
    /// The plants `plants` (1 to 4, each with `plants[0]`'s substeps) as lanes; a
    /// batch of fewer fills its other lanes with copies of the last, which are
    /// never reported.
    pub fn new(plants: &[Plant], kernel: Kernel) -> Self {
        assert!(
            (1..=LANES).contains(&plants.len()),
            "a batch holds 1 to 4 plants"
        );
        let substeps = plants[0].substeps;
        assert!(
            plants.iter().all(|p| p.substeps == substeps),
            "a batch's plants step together, so they share their substeps"
        );
        let lanes: [Plant; LANES] = std::array::from_fn(|i| plants[i.min(plants.len() - 1)]);
        Self {
            params: lanes.each_ref().map(|p| Params::of(&p.leg)),
            plants: lanes,
            substeps,
            kernel,
        }
    }

    /// Lane `i`'s plant, with its state.
    pub fn plant(&self, i: usize) -> &Plant {
        &self.plants[i]
    }

    /// [`Plant::advance`] in every lane given a torque: lane i holds `tau[i]` for
    /// `period[i]`. A lane without one (None) stays as it is, and so does a lane
    /// whose step fails, as a scalar plant does; its result is the scalar's error.
    pub fn advance(
        &mut self,
        tau: [Option<Vec3>; LANES],
        period: [f64; LANES],
    ) -> [Option<Result<State, Error>>; LANES] {
        let mut result: [Option<Result<State, Error>>; LANES] = Default::default();
        let mut h = [1.0; LANES];
        let mut held = [Vec3::zeros(); LANES];
        let mut active = [false; LANES];
        for i in 0..LANES {
            let Some(t) = tau[i] else { continue };
            match self.plants[i].substep(&t, period[i]) {
                Ok(step) => (h[i], held[i], active[i]) = (step, t, true),
                Err(e) => result[i] = Some(Err(e)),
            }
        }
        if !active.contains(&true) {
            return result;
        }
        let state = |f: fn(&State) -> &Vec3| {
            [0, 1, 2].map(|c| self.plants.each_ref().map(|p| f(&p.state)[c]))
        };
        let lanes = Lanes {
            q: state(|s| &s.q),
            qd: state(|s| &s.qd),
            tau: [0, 1, 2].map(|c| held.map(|t| t[c])),
            h,
        };
        let (q, qd, definite, finite) = self.kernel.run(&self.params, self.substeps, lanes);
        for i in 0..LANES {
            if !active[i] {
                continue;
            }
            result[i] = Some(if !definite[i] {
                Err(NOT_DEFINITE)
            } else if !finite[i] {
                Err(NOT_FINITE)
            } else {
                let state = State {
                    q: Vec3::new(q[0][i], q[1][i], q[2][i]),
                    qd: Vec3::new(qd[0][i], qd[1][i], qd[2][i]),
                };
                self.plants[i].state = state;
                Ok(state)
            });
        }
        result
    }
}

/// The kernel's input, component by component, lane by lane.
#[derive(Clone, Copy)]
struct Lanes {
    q: [[f64; LANES]; 3],
    qd: [[f64; LANES]; 3],
    tau: [[f64; LANES]; 3],
    h: [f64; LANES],
}

/// The substeps' end state, and per lane whether every step stayed definite
/// and finite until the first that did not (whose failure is the lane's).
type Stepped = (
    [[f64; LANES]; 3],
    [[f64; LANES]; 3],
    [bool; LANES],
    [bool; LANES],
);

impl Kernel {
    fn run(self, p: &[Params; LANES], n: u32, lanes: Lanes) -> Stepped {
        match self {
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 if std::arch::is_x86_feature_detected!("avx2") => {
                // SAFETY: this CPU has AVX2, checked on the line above.
                unsafe { substeps_avx2(p, n, lanes) }
            }
            _ => lane_by_lane(p, n, lanes),
        }
    }
}

/// The portable kernel: each lane in turn, through the scalar plant's code.
fn lane_by_lane(p: &[Params; LANES], n: u32, lanes: Lanes) -> Stepped {
    let (mut q, mut qd) = (lanes.q, lanes.qd);
    let (mut definite, mut finite) = ([true; LANES], [true; LANES]);
    for i in 0..LANES {
        let pick = |x: &[[f64; LANES]; 3]| [x[0][i], x[1][i], x[2][i]];
        let (mut qi, mut qdi, tau) = (pick(&q), pick(&qd), pick(&lanes.tau));
        for _ in 0..n {
            let (nq, nqd, d, f) = rk4_lanes(&p[i], qi, qdi, tau, lanes.h[i]);
            (definite[i], finite[i]) = (d, f);
            if !(d && f) {
                break;
            }
            (qi, qdi) = (nq, nqd);
        }
        for c in 0..3 {
            (q[c][i], qd[c][i]) = (qi[c], qdi[c]);
        }
    }
    (q, qd, definite, finite)
}

/// [`substeps`] in AVX2 registers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2")]
fn substeps_avx2(p: &[Params; LANES], n: u32, lanes: Lanes) -> Stepped {
    substeps::<crate::lanes::avx2::Avx4>(p, n, lanes)
}

/// `n` RK4 steps of every lane. A lane that fails keeps failing (its state may
/// be NaN), and reports its first failure: the one the scalar plant returns.
#[inline(always)]
fn substeps<T: Lanes4>(p: &[Params; LANES], n: u32, lanes: Lanes) -> Stepped {
    let p = Params::<T>::gather(p);
    let load = |x: [[f64; LANES]; 3]| [T::load(x[0]), T::load(x[1]), T::load(x[2])];
    let store = |x: [T; 3]| [x[0].store(), x[1].store(), x[2].store()];
    let (mut q, mut qd, tau, h) = (
        load(lanes.q),
        load(lanes.qd),
        load(lanes.tau),
        T::load(lanes.h),
    );
    let yes = T::splat(0.0).lt(T::splat(1.0));
    let (mut alive, mut not_definite, mut not_finite) = (yes, !yes, !yes);
    for _ in 0..n {
        let (nq, nqd, d, f) = rk4_lanes(&p, q, qd, tau, h);
        not_definite = not_definite | (alive & !d);
        not_finite = not_finite | (alive & d & !f);
        alive = alive & d & f;
        (q, qd) = (nq, nqd);
    }
    (
        store(q),
        store(qd),
        T::lanes(!not_definite),
        T::lanes(!not_finite),
    )
}
