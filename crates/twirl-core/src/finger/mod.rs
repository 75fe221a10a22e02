//! Finger kinematics, the hand geometry and the Jacobian transpose (eq 20).
