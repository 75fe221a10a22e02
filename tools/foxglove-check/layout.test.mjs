// Every topic and message path that twirl's Foxglove layout names exists in the schemas of
// real planar, 3D and tendon logs, and each path ends where its panel can show it.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { test } from "node:test";

import { logPaths, readLog } from "./logs.mjs";

const here = path.dirname(fileURLToPath(import.meta.url));
export const LAYOUT_FILE = path.join(here, "../../crates/twirl-cli/layout/twirl.json");

const NUMBERS = new Set(["double", "float", "int32", "uint32", "sint32", "fixed32", "sfixed32",
  "int64", "uint64", "sint64", "fixed64", "sfixed64"]);

/// The message paths the layout names, each with what its panel needs at the end of it.
function layoutPaths(layout) {
  const paths = [];
  for (const [id, config] of Object.entries(layout.configById)) {
    const kind = id.split("!")[0];
    if (kind === "Plot") {
      for (const p of config.paths) {
        paths.push({ panel: id, path: p.value, needs: "number" });
      }
      if (config.xAxisVal === "custom" || config.xAxisVal === "currentCustom") {
        paths.push({ panel: id, path: config.xAxisPath.value, needs: "number" });
      }
    } else if (kind === "StateTransitions") {
      for (const p of config.paths) {
        paths.push({ panel: id, path: p.value, needs: "value" });
      }
    }
  }
  return paths;
}

/// Resolves `messagePath` (`/topic.field[index].field`) against the log's channel types;
/// returns the final field's protobuf type, or throws saying where the path breaks.
function resolve(messagePath, channels) {
  const topic = [...channels.keys()]
    .filter((t) => messagePath.startsWith(`${t}.`))
    .sort((a, b) => b.length - a.length)[0];
  if (!topic) {
    throw new Error(`${messagePath}: no topic of the log starts it`);
  }
  let type = channels.get(topic).parsed.type;
  let fieldType;
  const segments = messagePath.slice(topic.length + 1).split(".");
  segments.forEach((segment, i) => {
    const match = /^([A-Za-z_][A-Za-z0-9_]*)(\[(\d+)\])?$/.exec(segment);
    if (!match) {
      throw new Error(`${messagePath}: cannot read segment ${segment}`);
    }
    const field = type.fields[match[1]];
    if (!field) {
      throw new Error(`${messagePath}: ${type.fullName} has no field ${match[1]}`);
    }
    if (match[2] && !field.repeated) {
      throw new Error(`${messagePath}: ${match[1]} is not an array`);
    }
    if (field.repeated && !match[2]) {
      throw new Error(`${messagePath}: ${match[1]} is an array, index it`);
    }
    field.resolve();
    if (i < segments.length - 1) {
      if (!field.resolvedType?.fields) {
        throw new Error(`${messagePath}: ${match[1]} is a ${field.type}, not a message`);
      }
      type = field.resolvedType;
    } else {
      fieldType = field.type;
    }
  });
  return fieldType;
}

const layout = JSON.parse(readFileSync(LAYOUT_FILE, "utf8"));

test("the layout has a 3D panel, plots and the gait", () => {
  const kinds = Object.keys(layout.configById).map((id) => id.split("!")[0]);
  for (const kind of ["3D", "Plot", "StateTransitions"]) {
    assert.ok(kinds.includes(kind), kind);
  }
  assert.ok(layoutPaths(layout).length >= 20);
});

for (const file of logPaths()) {
  const name = path.basename(file);

  test(`${name}: every message path of the layout is in the log's schemas`, async () => {
    const log = await readLog(file);
    for (const { panel, path: messagePath, needs } of layoutPaths(layout)) {
      const type = resolve(messagePath, log.channels);
      if (needs === "number") {
        assert.ok(NUMBERS.has(type), `${panel}: ${messagePath} is a ${type}, not a number`);
      } else {
        assert.ok(NUMBERS.has(type) || type === "string" || type === "bool", `${panel}: ${messagePath}`);
      }
    }
  });

  test(`${name}: the 3D panel's topics and followed frame are in the log`, async () => {
    const log = await readLog(file);
    const scene = Object.entries(layout.configById).find(([id]) => id.startsWith("3D!"))[1];
    for (const topic of Object.keys(scene.topics)) {
      assert.ok(log.channels.has(topic), topic);
    }
    const frames = new Set();
    for (const { value } of log.channels.get("/tf").messages) {
      for (const t of value.transforms) {
        frames.add(t.child_frame_id).add(t.parent_frame_id);
      }
    }
    assert.ok(frames.has(scene.followTf), `${scene.followTf} in ${[...frames]}`);
    for (const layer of Object.values(scene.layers)) {
      assert.ok(frames.has(layer.frameId), layer.frameId);
    }
  });
}

test("a path the logs lack is refused", async () => {
  const log = await readLog(logPaths()[0]);
  assert.throws(() => resolve("/contacts.fingers[0].no_such_field", log.channels), /no field/);
  assert.throws(() => resolve("/contacts.fingers.force_angle_deg", log.channels), /index it/);
  assert.throws(() => resolve("/nowhere.x", log.channels), /no topic/);
});
