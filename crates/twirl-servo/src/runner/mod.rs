//! The host runner: a real-time loop on a thread (std only).
