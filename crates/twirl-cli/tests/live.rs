//! `twirl sim --live`: a WebSocket client on 127.0.0.1 subscribes to `/bar/pose` as
//! Foxglove does and receives the run as it simulates, the same messages the log gets.
#![cfg(feature = "live")]

mod support;

use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use foxglove::messages::PoseInFrame;
use prost::Message as _;
use serde_json::{Value, json};
use tungstenite::client::IntoClientRequest;
use tungstenite::http::HeaderValue;
use tungstenite::{Message, WebSocket};

/// Longest wait for any one thing (the server's address, a message), so a broken server
/// fails the test instead of hanging it.
const PATIENCE: Duration = Duration::from_secs(120);

/// The bar's rotation about z of a pose, rad.
fn yaw(pose: &PoseInFrame) -> f64 {
    let q = pose.pose.unwrap().orientation.unwrap();
    2.0 * q.z.atan2(q.w)
}

/// Connects to `addr` with the Foxglove protocol and subscribes to `topic` as
/// subscription 1.
fn subscribe(addr: &str, topic: &str) -> WebSocket<TcpStream> {
    let stream = TcpStream::connect(addr).unwrap();
    stream.set_read_timeout(Some(PATIENCE)).unwrap();
    let mut request = format!("ws://{addr}").into_client_request().unwrap();
    request.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        HeaderValue::from_static("foxglove.sdk.v1"),
    );
    let (mut socket, _) = tungstenite::client(request, stream).unwrap();
    loop {
        let Message::Text(text) = socket.read().unwrap() else {
            continue;
        };
        let op: Value = serde_json::from_str(&text).unwrap();
        if op["op"] != "advertise" {
            continue;
        }
        let Some(channel) = op["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["topic"] == topic)
        else {
            continue;
        };
        assert_eq!(channel["encoding"], "protobuf");
        assert_eq!(channel["schemaName"], "foxglove.PoseInFrame");
        let subscribe = json!({
            "op": "subscribe",
            "subscriptions": [{ "id": 1, "channelId": channel["id"] }],
        });
        socket
            .send(Message::Text(subscribe.to_string().into()))
            .unwrap();
        return socket;
    }
}

/// The (log time, message) of every message on subscription 1 until the server closes.
fn receive(socket: &mut WebSocket<TcpStream>) -> Vec<(u64, Vec<u8>)> {
    let mut received = Vec::new();
    loop {
        match socket.read() {
            // Message data: opcode 1, subscription id (u32), log time (u64), payload.
            Ok(Message::Binary(data)) if data.first() == Some(&1) => {
                assert_eq!(u32::from_le_bytes(data[1..5].try_into().unwrap()), 1);
                let time = u64::from_le_bytes(data[5..13].try_into().unwrap());
                received.push((time, data[13..].to_vec()));
            }
            Ok(Message::Close(_)) | Err(_) => return received,
            Ok(_) => {}
        }
    }
}

#[test]
fn a_client_subscribed_to_the_bar_pose_receives_the_run_as_the_log_has_it() {
    let dir = support::scratch("live", "bar-pose");
    let out = dir.join("live.mcap");
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_twirl"))
        .args([
            "sim",
            "--live",
            "127.0.0.1:0",
            "--pace",
            "2",
            "--duration",
            "3",
        ])
        .args(["--out", out.to_str().unwrap(), "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The first stderr line says where the server listens (port 0: the system's choice).
    let stderr = child.stderr.take().unwrap();
    let (lines, line) = mpsc::channel();
    std::thread::spawn(move || {
        for l in BufReader::new(stderr).lines().map_while(Result::ok) {
            if lines.send(l).is_err() {
                break;
            }
        }
    });
    let announced = line.recv_timeout(PATIENCE).unwrap();
    let addr = announced
        .split("ws://")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .unwrap_or_else(|| panic!("no address in {announced:?}"))
        .to_owned();
    assert!(addr.starts_with("127.0.0.1:"), "{addr}");
    let mut socket = subscribe(&addr, "/bar/pose");
    let received = receive(&mut socket);

    let done = child.wait_with_output().unwrap();
    assert!(done.status.success(), "{done:?}");
    let summary: Value = serde_json::from_slice(&done.stdout).unwrap();
    // Held to the pace: a simulated second every half wall second, never faster.
    let simulated = summary["sim_seconds"].as_f64().unwrap();
    assert!(
        started.elapsed().as_secs_f64() >= 0.95 * simulated / 2.0,
        "{simulated} s simulated in {:?} at --pace 2",
        started.elapsed()
    );

    // Every received message is the log's own at that time.
    let bytes = std::fs::read(&out).unwrap();
    let logged: Vec<(u64, Vec<u8>)> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/bar/pose")
        .map(|m| (m.log_time, m.data.into_owned()))
        .collect();
    assert!(received.len() >= 10, "{} messages", received.len());
    for (time, data) in &received {
        let (_, in_log) = logged.iter().find(|(t, _)| t == time).unwrap();
        assert_eq!(data, in_log, "t = {time} ns");
    }
    // And they show the bar turning as the run reports: the rotation over the received
    // span, unwrapped, is the summary's less what happened outside it.
    let yaws: Vec<f64> = received
        .iter()
        .map(|(_, data)| yaw(&PoseInFrame::decode(data.as_slice()).unwrap()))
        .collect();
    let unwrapped = |angles: &[f64]| -> f64 {
        angles
            .windows(2)
            .map(|w| {
                let d = w[1] - w[0];
                d - (d / std::f64::consts::TAU).round() * std::f64::consts::TAU
            })
            .sum()
    };
    let logged_yaws: Vec<f64> = logged
        .iter()
        .map(|(_, data)| yaw(&PoseInFrame::decode(data.as_slice()).unwrap()))
        .collect();
    let first = logged
        .iter()
        .position(|(t, _)| *t == received[0].0)
        .unwrap();
    let last = logged
        .iter()
        .position(|(t, _)| *t == received.last().unwrap().0)
        .unwrap();
    let before = unwrapped(&logged_yaws[..=first]);
    let after = unwrapped(&logged_yaws[last..]);
    let seen = unwrapped(&yaws);
    let rotation = summary["rotation_deg"].as_f64().unwrap();
    assert!(
        ((before + seen + after).to_degrees() - rotation).abs() < 1.0,
        "{before} + {seen} + {after} rad against {rotation} deg"
    );
    assert!(
        seen.to_degrees().abs() > 1.0,
        "the bar turned while watched"
    );
}

#[test]
fn a_port_in_use_is_one_line_naming_the_address_and_writes_no_log() {
    let dir = support::scratch("live", "in-use");
    let out = dir.join("live.mcap");
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    let line = support::refused(
        &["sim", "--live", &addr, "--out", out.to_str().unwrap()],
        &["--live", &addr],
    );
    assert!(line.contains("cannot serve on"), "{line}");
    assert!(!out.exists(), "no log of a run that never started");
}
