//! Where a simulation's memory goes: the heap bytes each group of buffers uses.

/// The heap bytes a vector's elements use (its length; a capacity reserved beyond it is not resident
/// until it is written).
#[inline]
pub fn used<T>(v: &Vec<T>) -> usize {
    std::mem::size_of_val(v.as_slice())
}

/// Makes room in `v` for `len` items, and for half as many again when it must grow: a reused buffer whose
/// size follows the model (a body that spreads over more cells, gains ghosts or neighbours) is then
/// reallocated only once it has grown by half, not in every step that finds it a little larger.
pub(crate) fn room_for<T>(v: &mut Vec<T>, len: usize) {
    if v.capacity() < len {
        v.reserve_exact((len + len / 2).saturating_sub(v.len()));
    }
}

/// Gives a reused buffer `v` that has just been filled room for twice what it holds, if the fill had to
/// grow it (its capacity was `before`): the fills after it then allocate only once they hold twice as much.
/// A step that fills the buffer no fuller than any step before allocates nothing, and the first fills
/// leave the room in which a body that compresses or spreads (more neighbours, more ghosts) keeps growing.
pub(crate) fn keep_room<T>(v: &mut Vec<T>, before: usize) {
    if v.capacity() != before {
        v.reserve_exact(v.len());
    }
}

/// The heap bytes a simulation's buffers use, by group (see [`crate::Simulation::memory`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MemoryUse {
    /// `(group, bytes)`, in a fixed order.
    pub groups: Vec<(&'static str, usize)>,
}

impl MemoryUse {
    /// The sum over all groups.
    pub fn total(&self) -> usize {
        self.groups.iter().map(|(_, b)| b).sum()
    }

    /// The bytes of one group (0 if there is none of that name).
    pub fn of(&self, group: &str) -> usize {
        self.groups
            .iter()
            .filter(|(g, _)| *g == group)
            .map(|(_, b)| b)
            .sum()
    }
}
