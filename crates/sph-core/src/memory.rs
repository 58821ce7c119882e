//! Where a simulation's memory goes: the heap bytes each group of buffers uses.

/// The heap bytes a vector's elements use (its length; a capacity reserved beyond it is not resident
/// until it is written).
#[inline]
pub fn used<T>(v: &Vec<T>) -> usize {
    std::mem::size_of_val(v.as_slice())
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
