//! The twirling gait (Figures 2-4 and 3-3).
