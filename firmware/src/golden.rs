//! The golden cases' inputs, read from the text of `golden.txt`. A module
//! of the firmware and (by `#[path]`) of the host test that writes the
//! file, tests/servo_golden.rs, so both read exactly the same numbers.
//!
//! A case is a block of lines:
//!
//! ```text
//! case <n> <label>
//! q <9 joint angles, rad, finger by finger>
//! qd <9 joint rates, rad/s>
//! object none | object <x y z m> <vx vy vz m/s>
//! finger <i> world <x y z> | tip <j> | object
//!   setpoint <r_o theta_o phi_o> <bias r theta phi> <k r theta phi> <k_v>
//!   turn <rotation vector, rad> damping world|origin [hold <dx dy dz> <k> <b>]
//! torque <i>: ...    (or `error: ...`): what the tick must give
//! ```
//!
//! The `finger` line is one line. Numbers are Rust's shortest round-trip
//! form, so reading gives back the bits that were written.

use nalgebra::{Isometry3, Rotation3, Vector3};
use twirl_core::spherical::SphericalSetpoint;
use twirl_servo::force_servo::{
    DampingReference, DistalHold, FingerSetpoint, HandInput, ObjectEstimate, Origin,
};

/// One case's inputs.
#[derive(Debug, Clone, Copy)]
pub struct Case<'a> {
    /// Its number in the file.
    pub number: u32,
    /// What it exercises (one word).
    pub label: &'a str,
    /// Joint angles, rates and the object estimate.
    pub input: HandInput,
    /// The three set points.
    pub setpoints: [FingerSetpoint; 3],
}

/// Why a line did not read, and which.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParseError {
    /// 1-based line number.
    pub line: usize,
}

/// The cases of `text`, in order; reading stops at the first bad line.
pub fn cases(text: &str) -> impl Iterator<Item = Result<Case<'_>, ParseError>> {
    let mut lines = text.lines().enumerate().peekable();
    core::iter::from_fn(move || {
        // Skip to the next case header.
        loop {
            let (_, line) = lines.peek()?;
            if line.starts_with("case ") {
                break;
            }
            lines.next();
        }
        let mut next = || lines.next().map(|(i, l)| (i + 1, l));
        Some(read_case(&mut next))
    })
}

fn read_case<'a>(
    next: &mut impl FnMut() -> Option<(usize, &'a str)>,
) -> Result<Case<'a>, ParseError> {
    let (n, header) = next().ok_or(ParseError { line: 0 })?;
    let bad = |line| ParseError { line };
    let mut words = header.split_whitespace().skip(1);
    let number = words.next().and_then(|w| w.parse().ok()).ok_or(bad(n))?;
    let label = words.next().ok_or(bad(n))?;
    let (n, q_line) = next().ok_or(bad(n))?;
    let q: [f32; 9] = numbers(q_line, "q").ok_or(bad(n))?;
    let (n, qd_line) = next().ok_or(bad(n))?;
    let qd: [f32; 9] = numbers(qd_line, "qd").ok_or(bad(n))?;
    let (n, object_line) = next().ok_or(bad(n))?;
    let object = if object_line == "object none" {
        None
    } else {
        let o: [f32; 6] = numbers(object_line, "object").ok_or(bad(n))?;
        Some(ObjectEstimate {
            pose: Isometry3::translation(o[0], o[1], o[2]),
            velocity: Vector3::new(o[3], o[4], o[5]),
        })
    };
    let mut setpoints = [FingerSetpoint::new(Origin::ObjectCentre, SphericalSetpoint::IDLE); 3];
    for (i, slot) in setpoints.iter_mut().enumerate() {
        let (n, line) = next().ok_or(bad(n))?;
        *slot = finger(line, i).ok_or(bad(n))?;
    }
    let mut input = HandInput::new(
        core::array::from_fn(|f| core::array::from_fn(|j| q[3 * f + j])),
        core::array::from_fn(|f| core::array::from_fn(|j| qd[3 * f + j])),
    );
    input.object = object;
    Ok(Case {
        number,
        label,
        input,
        setpoints,
    })
}

/// `N` numbers after the word `name`, and nothing else.
fn numbers<const N: usize>(line: &str, name: &str) -> Option<[f32; N]> {
    let mut words = line.split_whitespace();
    (words.next()? == name).then_some(())?;
    let v = take(&mut words)?;
    words.next().is_none().then_some(v)
}

fn take<'a, const N: usize>(words: &mut impl Iterator<Item = &'a str>) -> Option<[f32; N]> {
    let mut v = [0.0; N];
    for slot in &mut v {
        *slot = words.next()?.parse().ok()?;
    }
    Some(v)
}

fn finger(line: &str, index: usize) -> Option<FingerSetpoint> {
    let mut w = line.split_whitespace();
    (w.next()? == "finger" && w.next()?.parse::<usize>().ok()? == index).then_some(())?;
    let origin = match w.next()? {
        "world" => Origin::World(take::<3>(&mut w)?.into()),
        "tip" => Origin::Fingertip(w.next()?.parse().ok()?),
        "object" => Origin::ObjectCentre,
        _ => return None,
    };
    (w.next()? == "setpoint").then_some(())?;
    let s: [f32; 10] = take(&mut w)?;
    (w.next()? == "turn").then_some(())?;
    let turn: [f32; 3] = take(&mut w)?;
    (w.next()? == "damping").then_some(())?;
    let damping_reference = match w.next()? {
        "world" => DampingReference::World,
        "origin" => DampingReference::Origin,
        _ => return None,
    };
    let distal = match w.next() {
        None => None,
        Some("hold") => {
            let h: [f32; 5] = take(&mut w)?;
            Some(DistalHold {
                direction: Vector3::new(h[0], h[1], h[2]),
                stiffness_nm_per_rad: h[3],
                damping_nms_per_rad: h[4],
            })
        }
        Some(_) => return None,
    };
    w.next().is_none().then_some(())?;
    Some(FingerSetpoint {
        origin,
        orientation: if turn == [0.0; 3] {
            Rotation3::identity()
        } else {
            Rotation3::new(turn.into())
        },
        spherical: SphericalSetpoint {
            r_o: s[0],
            theta_o: s[1],
            phi_o: s[2],
            bias: Vector3::new(s[3], s[4], s[5]),
            stiffness: Vector3::new(s[6], s[7], s[8]),
            damping: s[9],
        },
        damping_reference,
        distal,
    })
}
