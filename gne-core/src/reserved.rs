//! A vector whose clone keeps the memory reserved in the original.
//!
//! `Vec::clone` allocates only the length. A solver is compiled once and
//! cloned for every use (the study copies a compiled template for every car
//! and race), and its scratch vectors are reserved up front so that no
//! solve allocates: cloned as plain vectors, they would grow inside the
//! clone's first solve.
//! The fields that rely on reserved memory are [`Reserved`].

use std::ops::{Deref, DerefMut};

/// A `Vec` whose [`Clone`] reserves the original's capacity (it derefs to
/// the `Vec` for everything else).
#[derive(Debug, Default, PartialEq)]
pub(crate) struct Reserved<T>(Vec<T>);

impl<T> Reserved<T> {
    /// An empty vector with room for `capacity` elements.
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        Self(Vec::with_capacity(capacity))
    }
}

impl<T: Clone> Clone for Reserved<T> {
    fn clone(&self) -> Self {
        let mut copy = Vec::with_capacity(self.0.capacity());
        copy.extend_from_slice(&self.0);
        Self(copy)
    }
}

impl<T> Deref for Reserved<T> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.0
    }
}

impl<T> DerefMut for Reserved<T> {
    fn deref_mut(&mut self) -> &mut Vec<T> {
        &mut self.0
    }
}

impl<'a, T> IntoIterator for &'a Reserved<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl<'a, T> IntoIterator for &'a mut Reserved<T> {
    type Item = &'a mut T;
    type IntoIter = std::slice::IterMut<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter_mut()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clone_keeps_the_capacity_and_the_contents() {
        let mut v: Reserved<f64> = Reserved::with_capacity(100);
        v.extend_from_slice(&[1.0, 2.0]);
        let c = v.clone();
        assert!(c.capacity() >= 100);
        assert_eq!(*c, vec![1.0, 2.0]);
        // A plain vector's clone does not: the reason for the type.
        let plain: Vec<f64> = Vec::with_capacity(100);
        assert!(plain.clone().capacity() < 100);
    }
}
