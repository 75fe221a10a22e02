// Opens twirl logs the way Foxglove opens a local MCAP file: @mcap/core's indexed reader
// with @mcap/support's decompression, each channel's protobuf schema turned into
// protobufjs types by @mcap/support, messages decoded and converted to plain objects with
// defaults filled in (what Foxglove's panels see: a field with explicit presence that is
// left out stays out).
import { readFile } from "node:fs/promises";
import path from "node:path";

import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers, protobufFromBinaryDescriptor } from "@mcap/support";

// The logs to read: planar.mcap, 3d.mcap, tendons.mcap and tactile.mcap in $TWIRL_LOGS
// (run.sh makes them).
export const LOG_NAMES = ["planar.mcap", "3d.mcap", "tendons.mcap", "tactile.mcap"];

export function logPaths() {
  const dir = process.env.TWIRL_LOGS;
  if (!dir) {
    throw new Error("TWIRL_LOGS is not set: run tools/foxglove-check/run.sh, which writes the logs");
  }
  return LOG_NAMES.map((name) => path.join(dir, name));
}

/// The channel's decoder: throws, as Foxglove's would, if its schema cannot be turned into a
/// type named as the schema is.
export function parseChannel(channel) {
  const { schema, messageEncoding } = channel;
  if (messageEncoding !== "protobuf" || schema?.encoding !== "protobuf") {
    throw new Error(`${channel.topic}: ${messageEncoding} with a ${schema?.encoding} schema, not protobuf`);
  }
  const root = protobufFromBinaryDescriptor(schema.data);
  root.resolveAll();
  const type = root.lookupType(schema.name);
  if (type.fullName !== `.${schema.name}`) {
    throw new Error(`${channel.topic}: schema ${schema.name} resolves to ${type.fullName}`);
  }
  return {
    type,
    deserialize: (data) => type.toObject(type.decode(data), { defaults: true }),
  };
}

/// Reads `file` whole: its channels (with schemas and decoders) and every message decoded.
export async function readLog(file) {
  const bytes = await readFile(file);
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: await loadDecompressHandlers(),
  });
  const channels = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    channels.set(id, { topic: channel.topic, messageEncoding: channel.messageEncoding, schema });
  }
  const byTopic = new Map();
  for (const channel of channels.values()) {
    byTopic.set(channel.topic, { ...channel, parsed: undefined, parseError: undefined, messages: [] });
  }
  for (const channel of byTopic.values()) {
    try {
      channel.parsed = parseChannel(channel);
    } catch (error) {
      channel.parseError = error;
    }
  }
  for await (const message of reader.readMessages()) {
    const channel = byTopic.get(channels.get(message.channelId).topic);
    if (channel.parsed) {
      channel.messages.push({ logTime: message.logTime, value: channel.parsed.deserialize(message.data) });
    }
  }
  return { file, channels: byTopic, statistics: reader.statistics };
}
