//! What the controllers of one race may share across its scenarios.

use std::any::Any;
use std::cell::RefCell;
use std::sync::Arc;

/// Values that the controllers of one race's scenarios share: the study
/// runs a race's scenarios on one worker, one after the other, with one
/// `RaceScratch`, so what a scenario's controllers leave here the next
/// scenario's find, and nothing depends on which worker ran which race or
/// how many there are. One value per type.
///
/// ```
/// use gne_examples::study::RaceScratch;
/// use std::sync::atomic::{AtomicUsize, Ordering};
///
/// let scratch = RaceScratch::default();
/// scratch.get_or_insert_with(AtomicUsize::default).fetch_add(1, Ordering::Relaxed);
/// let seen = scratch.get_or_insert_with(|| AtomicUsize::new(10));
/// assert_eq!(seen.load(Ordering::Relaxed), 1);
/// ```
#[derive(Default)]
pub struct RaceScratch(RefCell<Vec<Arc<dyn Any + Send + Sync>>>);

impl RaceScratch {
    /// The value of type `T` kept here, made by `make` at the first call.
    pub fn get_or_insert_with<T: Any + Send + Sync>(&self, make: impl FnOnce() -> T) -> Arc<T> {
        let mut values = self.0.borrow_mut();
        if let Some(found) = values
            .iter()
            .find_map(|v| Arc::clone(v).downcast::<T>().ok())
        {
            return found;
        }
        let value = Arc::new(make());
        values.push(Arc::clone(&value) as Arc<dyn Any + Send + Sync>);
        value
    }
}

impl std::fmt::Debug for RaceScratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RaceScratch")
            .field("values", &self.0.borrow().len())
            .finish()
    }
}
