// Every channel of real planar, 3D and tendon logs parses, and every message decodes, as
// Foxglove's decoder sees it.
import assert from "node:assert/strict";
import path from "node:path";
import { test } from "node:test";

import { logPaths, readLog } from "./logs.mjs";

const ALWAYS = [
  ["/scene", "foxglove.SceneUpdate"],
  ["/tf", "foxglove.FrameTransforms"],
  ["/bar/pose", "foxglove.PoseInFrame"],
  ["/fingers/joints", "twirl.FingerJoints"],
  ["/fingers/force", "twirl.CommandedForce"],
  ["/contacts", "twirl.Contacts"],
  ["/gait", "twirl.Gait"],
  ["/servo", "twirl.ServoTiming"],
  // Every log here runs the default paper gait, whose controller keeps a pose estimate.
  ["/bar/estimate", "foxglove.PoseInFrame"],
];

for (const file of logPaths()) {
  const name = path.basename(file);

  test(`${name}: every channel parses and every message decodes`, async () => {
    const log = await readLog(file);
    const expected = new Map(ALWAYS);
    if (name === "tendons.mcap") {
      expected.set("/tendons", "twirl.Tendons");
    }
    if (name === "tactile.mcap") {
      expected.set("/tactile", "twirl.Tactile");
    }
    // Written from the first frame after a regrasp completes: the short logs here may
    // end before one does.
    if (log.channels.has("/gait/regrasp")) {
      expected.set("/gait/regrasp", "twirl.Regrasp");
    }
    assert.deepEqual(
      new Map([...log.channels].map(([topic, c]) => [topic, c.schema.name])),
      expected,
    );
    let decoded = 0n;
    for (const [topic, channel] of log.channels) {
      assert.equal(channel.parseError, undefined, `${topic}: ${channel.parseError}`);
      // A one-regrasp log ends with the frame that records its regrasp.
      const least = topic === "/gait/regrasp" ? 1 : 2;
      assert.ok(channel.messages.length >= least, `${topic}: ${channel.messages.length} messages`);
      decoded += BigInt(channel.messages.length);
    }
    assert.equal(decoded, log.statistics.messageCount, "every message of the file decoded");
    // Eq 13's prediction is there, or left out with its reason beside it.
    for (const { value } of log.channels.get("/gait/regrasp")?.messages ?? []) {
      if ("predicted_slip_deg" in value) {
        assert.equal(typeof value.predicted_slide_mm, "number", JSON.stringify(value));
        assert.equal(value.no_prediction_because, "", JSON.stringify(value));
      } else {
        assert.ok(value.no_prediction_because.length > 0, JSON.stringify(value));
      }
    }
  });

  test(`${name}: an angle with no value is left out, its reason beside it`, async () => {
    const log = await readLog(file);
    let inAir = 0;
    let touching = 0;
    for (const { value } of log.channels.get("/contacts").messages) {
      assert.equal(typeof value.bar_rotation_deg, "number");
      for (const finger of value.fingers) {
        if (finger.in_contact) {
          touching += 1;
          assert.equal(typeof finger.force_angle_deg, "number");
          assert.ok(Math.abs(finger.force_angle_deg) <= 180, JSON.stringify(finger));
          assert.equal(typeof finger.friction_angle_deg, "number");
          assert.equal(finger.no_angles_because, "");
        } else {
          inAir += 1;
          assert.ok(!("force_angle_deg" in finger), JSON.stringify(finger));
          assert.ok(!("friction_angle_deg" in finger), JSON.stringify(finger));
          assert.equal(finger.no_angles_because, "in the air");
        }
      }
    }
    assert.ok(touching > 0, "some finger touches the bar");
    if (name === "planar.mcap") {
      assert.ok(inAir > 0, "a finger leaves the bar to regrasp");
    }
  });

  test(`${name}: timestamps are the log times and /bar/pose is a unit quaternion in world`, async () => {
    const log = await readLog(file);
    for (const { logTime, value } of log.channels.get("/bar/pose").messages) {
      // google.protobuf.Timestamp: seconds (an int64, a Long) and nanos.
      const { seconds, nanos } = value.timestamp;
      assert.equal(BigInt(seconds.toString()) * 1_000_000_000n + BigInt(nanos), logTime);
      assert.equal(value.frame_id, "world");
      const { x, y, z, w } = value.pose.orientation;
      assert.ok(Math.abs(Math.hypot(x, y, z, w) - 1) < 1e-6);
    }
  });
}
