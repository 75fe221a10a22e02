//! The animation of a synthetic run, read back from the SVG text.

use super::*;
use crate::log::synthetic::rotating_bar;

/// The value of `name="..."` in `tag`.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// Every `<animate .../>` element, in document order.
fn animations(svg: &str) -> Vec<&str> {
    svg.match_indices("<animate ")
        .map(|(i, _)| &svg[i..i + svg[i..].find("/>").unwrap()])
        .collect()
}

/// Checks that tags nest: every `<x ...>` closed by `</x>` or written `<x .../>`.
fn well_formed(svg: &str) -> Result<(), String> {
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(open) = rest.find('<') {
        let close = rest[open..].find('>').ok_or("unclosed tag")? + open;
        let tag = &rest[open + 1..close];
        if let Some(name) = tag.strip_prefix('/') {
            match stack.pop() {
                Some(top) if top == name => {}
                other => return Err(format!("</{name}> closes {other:?}")),
            }
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().ok_or("empty tag")?);
        }
        rest = &rest[close + 1..];
    }
    if stack.is_empty() {
        Ok(())
    } else {
        Err(format!("left open: {stack:?}"))
    }
}

fn points(list: &str) -> Vec<[f64; 2]> {
    list.split(' ')
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            [x.parse().unwrap(), y.parse().unwrap()]
        })
        .collect()
}

#[test]
fn the_bar_turns_a_quarter_as_the_run_does() {
    let frames = rotating_bar(std::f64::consts::FRAC_PI_2, 11, 1_000_000_000);
    let svg = render_svg(&frames, &AnimateOptions::default()).unwrap();
    well_formed(&svg).unwrap();
    let bar = animations(&svg)[0];
    assert_eq!(attribute(bar, "attributeName"), Some("points"));
    assert_eq!(attribute(bar, "calcMode"), Some("linear"));
    let values: Vec<&str> = attribute(bar, "values").unwrap().split(';').collect();
    assert_eq!(values.len(), frames.len());
    let (first, last) = (points(values[0]), points(values[10]));
    // SVG y points down: a counter-clockwise quarter turn takes (x, y) to (y, -x) there.
    for (a, b) in first.iter().zip(&last) {
        assert!(
            (b[0] - a[1]).abs() < 0.02 && (b[1] + a[0]).abs() < 0.02,
            "{a:?} {b:?}"
        );
    }
    // 4 cm across flats: the first vertex sits at the circumradius, 23.09 mm.
    let r = (first[0][0].powi(2) + first[0][1].powi(2)).sqrt();
    assert!((r - 23.09).abs() < 0.01, "{r}");
}

#[test]
fn every_animation_has_one_value_a_frame_and_loops_over_the_run() {
    let frames = rotating_bar(1.0, 17, 3_400_000_000);
    let svg = render_svg(
        &frames,
        &AnimateOptions {
            speed: 2.0,
            width_px: 400,
        },
    )
    .unwrap();
    let all = animations(&svg);
    assert!(all.len() > 10);
    for a in all {
        assert_eq!(
            attribute(a, "values").unwrap().split(';').count(),
            17,
            "{a}"
        );
        assert_eq!(attribute(a, "keyTimes").unwrap().split(';').count(), 17);
        assert_eq!(attribute(a, "dur"), Some("1.700s"), "3.4 s at double speed");
        assert_eq!(attribute(a, "repeatCount"), Some("indefinite"));
    }
}

#[test]
fn a_finger_in_the_air_hides_its_contact_and_a_slip_turns_orange() {
    let frames = rotating_bar(1.0, 9, 1_000_000_000);
    let svg = render_svg(&frames, &AnimateOptions::default()).unwrap();
    let finger1 =
        &svg[svg.find("class=\"finger 1\"").unwrap()..svg.find("class=\"finger 2\"").unwrap()];
    let contact = &finger1[finger1.find("class=\"contact\"").unwrap()..];
    let shown = animations(contact)
        .into_iter()
        .rfind(|a| attribute(a, "attributeName") == Some("opacity"))
        .unwrap();
    let expected: Vec<&str> = frames
        .iter()
        .map(|f| {
            if f.fingers[0].contact.is_some() {
                "1"
            } else {
                "0"
            }
        })
        .collect();
    assert!(expected.contains(&"0") && expected.contains(&"1"));
    assert_eq!(attribute(shown, "values").unwrap(), expected.join(";"));

    let finger2 = &svg[svg.find("class=\"finger 2\"").unwrap()..];
    let fill = animations(finger2)
        .into_iter()
        .find(|a| attribute(a, "attributeName") == Some("fill"))
        .unwrap();
    let slipping = frames
        .iter()
        .filter(|f| f.fingers[1].contact.unwrap().slipping)
        .count();
    let orange = attribute(fill, "values")
        .unwrap()
        .matches("#ff8c00")
        .count();
    assert_eq!(orange, slipping);
    assert!(slipping > 0);
}

#[test]
fn the_gait_label_shows_each_phase_in_turn() {
    let frames = rotating_bar(1.0, 12, 1_000_000_000);
    let svg = render_svg(&frames, &AnimateOptions::default()).unwrap();
    let texts = svg.matches("<text ").count();
    assert_eq!(texts, 3, "one text a distinct label");
    assert!(svg.contains(">phase b, regrasps: 1<"));
}

#[test]
fn the_view_box_holds_every_drawn_point() {
    let frames = rotating_bar(3.0, 30, 1_000_000_000);
    let svg = render_svg(&frames, &AnimateOptions::default()).unwrap();
    let view: Vec<f64> = attribute(&svg, "viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let inside = |[x, y]: [f64; 2]| {
        x >= view[0] && x <= view[0] + view[2] && y >= view[1] && y <= view[1] + view[3]
    };
    for a in animations(&svg) {
        if attribute(a, "attributeName") == Some("points") {
            for list in attribute(a, "values").unwrap().split(';') {
                assert!(points(list).into_iter().all(inside), "{list}");
            }
        }
    }
}

#[test]
fn degenerate_frames_still_draw_numbers() {
    let mut frames = rotating_bar(1.0, 3, 0);
    frames[1].bar.orientation_xyzw = [f64::NAN; 4];
    frames[1].fingers[2].tip.position_m = [f64::INFINITY; 3];
    frames[2].fingers.pop();
    frames[0].bar.cross_section_m.clear();
    let svg = render_svg(
        &frames,
        &AnimateOptions {
            speed: f64::NAN,
            width_px: 0,
        },
    )
    .unwrap();
    well_formed(&svg).unwrap();
    for bad in ["NaN", "inf"] {
        assert!(!svg.contains(bad), "{bad} in the SVG");
    }
}

#[test]
fn no_frames_is_an_error_and_an_existing_file_is_kept() {
    assert!(matches!(
        render_svg(&[], &AnimateOptions::default()),
        Err(AnimateError::NoFrames)
    ));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.svg");
    let frames = rotating_bar(1.0, 5, 1_000_000_000);
    write_svg(&path, &frames, &AnimateOptions::default(), false).unwrap();
    let first = std::fs::read_to_string(&path).unwrap();
    assert!(first.starts_with("<svg"));
    let err = write_svg(&path, &frames[..2], &AnimateOptions::default(), false).unwrap_err();
    assert!(err.to_string().contains("--force"), "{err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), first);
    write_svg(&path, &frames[..2], &AnimateOptions::default(), true).unwrap();
    assert_ne!(std::fs::read_to_string(&path).unwrap(), first);
}
