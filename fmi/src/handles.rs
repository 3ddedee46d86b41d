//! The registry of live handles. A C host holds instances and FMU states alike as
//! `void*`, and mixing them up is an easy mistake; every pointer the layer hands out
//! is recorded here with its kind and handle type, and every pointer a host passes
//! in is looked up before it is touched. A pointer that is not live, or is live as
//! the other kind, is an error, never a cast.
//!
//! The handle type is a layer's instance type (`Instance<M, H>`), for instances and
//! their FMU states alike: two models in one process, or the FMI 2.0 and FMI 3.0
//! layers of one library, never see each other's handles as their own.

use std::any::TypeId;
use std::collections::HashMap;
use std::sync::{Mutex, MutexGuard, PoisonError};

/// What a live address is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Instance,
    /// An FMU state, owned by the instance at `owner`: freed with it.
    State {
        owner: usize,
    },
}

#[derive(Clone, Copy, Debug)]
struct Entry {
    kind: Kind,
    /// The handle type, so that two models or layers never see each other's handles.
    model: TypeId,
}

static LIVE: Mutex<Option<HashMap<usize, Entry>>> = Mutex::new(None);

fn live() -> MutexGuard<'static, Option<HashMap<usize, Entry>>> {
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

pub fn register<M: 'static>(ptr: usize, kind: Kind) {
    live().get_or_insert_with(HashMap::new).insert(
        ptr,
        Entry {
            kind,
            model: TypeId::of::<M>(),
        },
    );
}

/// What `ptr` is for handle type `M`, if it is live as one.
pub fn kind_of<M: 'static>(ptr: usize) -> Option<Kind> {
    live()
        .as_ref()?
        .get(&ptr)
        .filter(|e| e.model == TypeId::of::<M>())
        .map(|e| e.kind)
}

/// Whether `ptr` is live as a handle of any type: a pointer that another model
/// or layer of this library handed out.
pub fn is_live(ptr: usize) -> bool {
    live().as_ref().is_some_and(|map| map.contains_key(&ptr))
}

/// Forgets `ptr` if it is live as `kind`; true when it was.
pub fn unregister<M: 'static>(ptr: usize, kind: Kind) -> bool {
    let mut live = live();
    let Some(map) = live.as_mut() else {
        return false;
    };
    let matches = map
        .get(&ptr)
        .is_some_and(|e| e.kind == kind && e.model == TypeId::of::<M>());
    if matches {
        map.remove(&ptr);
    }
    matches
}

/// Forgets every state owned by `owner` and returns their addresses, to be freed.
pub fn unregister_states_of<M: 'static>(owner: usize) -> Vec<usize> {
    let mut live = live();
    let Some(map) = live.as_mut() else {
        return Vec::new();
    };
    let model = TypeId::of::<M>();
    let owned: Vec<usize> = map
        .iter()
        .filter(|(_, e)| e.model == model && e.kind == Kind::State { owner })
        .map(|(p, _)| *p)
        .collect();
    for p in &owned {
        map.remove(p);
    }
    owned
}
