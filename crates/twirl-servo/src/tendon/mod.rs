//! The tendon layer: n+1 tendons per finger and the tension PD servo.
