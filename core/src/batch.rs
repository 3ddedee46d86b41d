//! Closed loops in lock-step, four at a time: each run's controller ticks on
//! its own, and their plants advance together in one [`Batch`].
//!
//! Every run goes through [`ClosedLoop::tick`], the one control tick, with a
//! [`Measured`] port whose state the batch sets; the batch's lanes are the
//! scalar plant's bits, so each run here is the bits of [`ClosedLoop::new`]'s
//! embedded run, its status and its message (`study/tests/batch.rs`). Only
//! the map and the study batch: an FMU runs one loop, scalar.

use quadleg_leg::Plant;
use quadleg_leg::batch::Batch;

pub use quadleg_leg::batch::{Kernel, LANES};

use crate::Error;
use crate::config::Config;
use crate::control::ControllerKind;
use crate::port::Measured;
use crate::sim::{ClosedLoop, Sample, initial_joints};

/// How one run ended.
#[derive(Debug)]
pub enum Ended {
    /// It could not start: what [`ClosedLoop::new`] would have said.
    Failed(Error),
    /// A tick failed after it started.
    Diverged(Error),
    /// Every tick ran: the loop, with its metrics and its last sample.
    Finished(Box<ClosedLoop<Measured>>),
}

/// Runs each `(config, controller)` over its path's duration, lanes of four
/// where runs share their ticks and substeps (neighbours in `runs` should, to
/// fill the lanes). `on_tick(i, sample)` sees every completed sample of run i.
pub fn run_all(
    runs: &[(&Config, ControllerKind)],
    kernel: Kernel,
    mut on_tick: impl FnMut(usize, &Sample),
) -> Vec<Ended> {
    let key = |i: usize| (runs[i].0.ticks(), runs[i].0.plant.substeps);
    let mut ended: Vec<Option<Ended>> = runs.iter().map(|_| None).collect();
    let mut group = Group::default();
    for (i, &(config, kind)) in runs.iter().enumerate() {
        match start(config, kind) {
            Ok((l, p)) => {
                if group.lanes.first().is_some_and(|&j| key(j) != key(i)) {
                    group.finish(kernel, key(group.lanes[0]).0, &mut ended, &mut on_tick);
                }
                group.loops.push(Some(l));
                group.plants.push(p);
                group.lanes.push(i);
            }
            Err(e) => ended[i] = Some(Ended::Failed(e)),
        }
        if group.lanes.len() == LANES || (i + 1 == runs.len() && !group.lanes.is_empty()) {
            group.finish(kernel, key(group.lanes[0]).0, &mut ended, &mut on_tick);
        }
    }
    ended
        .into_iter()
        .map(|e| e.expect("every run ends"))
        .collect()
}

/// Started runs that share their ticks and substeps, waiting to fill a batch.
#[derive(Default)]
struct Group {
    loops: Vec<Option<ClosedLoop<Measured>>>,
    plants: Vec<Plant>,
    /// Each lane's index in the runs.
    lanes: Vec<usize>,
}

impl Group {
    /// Runs the group's `ticks` and empties it.
    fn finish(
        &mut self,
        kernel: Kernel,
        ticks: u64,
        ended: &mut [Option<Ended>],
        on_tick: &mut impl FnMut(usize, &Sample),
    ) {
        step_all(
            &mut self.loops,
            &self.plants,
            &self.lanes,
            ticks,
            kernel,
            ended,
            on_tick,
        );
        self.loops.clear();
        self.plants.clear();
        self.lanes.clear();
    }
}

/// The run's loop and its plant, or why it cannot start: the embedded
/// [`ClosedLoop::new`]'s checks, in its order.
fn start(config: &Config, kind: ControllerKind) -> Result<(ClosedLoop<Measured>, Plant), Error> {
    let mut plant = None;
    let l = ClosedLoop::with_port(config, kind, |config| {
        let p = Plant::new(&config.leg, &config.plant, initial_joints(config)?)?;
        plant = Some(p);
        Ok(Measured { state: p.state })
    })?;
    Ok((l, plant.expect("the port was built")))
}

/// Ticks the loops of `lanes` (runs sharing ticks and substeps) to the end.
fn step_all(
    loops: &mut [Option<ClosedLoop<Measured>>],
    plants: &[Plant],
    lanes: &[usize],
    ticks: u64,
    kernel: Kernel,
    ended: &mut [Option<Ended>],
    on_tick: &mut impl FnMut(usize, &Sample),
) {
    let mut batch = Batch::new(plants, kernel);
    let mut period = [1.0; LANES];
    for (lane, l) in loops.iter().enumerate() {
        period[lane] = l.as_ref().map_or(1.0, |l| l.period);
    }
    for _ in 0..ticks {
        let mut tau = [None; LANES];
        for (lane, slot) in loops.iter_mut().enumerate() {
            let Some(l) = slot else { continue };
            match l.tick() {
                Ok(sample) => {
                    on_tick(lanes[lane], &sample);
                    tau[lane] = Some(l.applied);
                }
                Err(e) => {
                    ended[lanes[lane]] = Some(Ended::Diverged(e));
                    *slot = None;
                }
            }
        }
        if tau.iter().all(Option::is_none) {
            break;
        }
        for (lane, result) in batch.advance(tau, period).into_iter().enumerate() {
            match result {
                Some(Ok(state)) => {
                    if let Some(l) = &mut loops[lane] {
                        l.port.state = state;
                    }
                }
                Some(Err(e)) => {
                    ended[lanes[lane]] = Some(Ended::Diverged(e.into()));
                    loops[lane] = None;
                }
                None => {}
            }
        }
    }
    for (lane, slot) in loops.iter_mut().enumerate() {
        if let Some(mut l) = slot.take() {
            l.settle();
            ended[lanes[lane]] = Some(Ended::Finished(Box::new(l)));
        }
    }
}
