// Reads a sleigh-record MCAP file with the official MCAP TypeScript readers (@mcap/core: the
// stream reader over every record with CRC checks, and, when the file has a summary, the indexed
// reader through the footer, chunk indexes and message indexes) and decodes every message with
// @foxglove/omgidl-serialization from the omgidl schema stored in the file. Prints one JSON
// object on stdout: per topic the message count of each reader, the encapsulation kinds seen,
// every decoded message (64-bit integers as numbers when exact, else strings), and per topic the
// messages the decoder could not read with its first error. (@foxglove/omgidl-serialization
// 1.0.3, the newest on the registry here, does not read the DHEADER that XCDR2 puts before a
// sequence of non-primitive elements, e.g. InstanceInfo.params: client/record/README.md.)
//   usage: node mcap_check.js FILE [--no-index]     (NODE_PATH: the packages of package.json)
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { FileHandleReadable } = require("@mcap/nodejs");
const { loadDecompressHandlers } = require("@mcap/support");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

function plain(v) {
  if (typeof v === "bigint") return Number.isSafeInteger(Number(v)) ? Number(v) : v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v !== null && typeof v === "object") {
    const o = {};
    for (const [k, x] of Object.entries(v)) o[k] = plain(x);
    return o;
  }
  return v;
}

function bump(counts, topic) {
  counts[topic] = (counts[topic] || 0) + 1;
}

async function main() {
  const [path, ...flags] = process.argv.slice(2);
  if (!path) throw new Error("usage: node mcap_check.js FILE [--no-index]");
  const decompressHandlers = await loadDecompressHandlers();
  const out = {};

  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(fs.readFileSync(path));
  const channels = new Map();
  const schemas = new Map();
  const decoders = new Map();
  const counts = {};
  const encapsulations = {};
  const messages = {};
  const undecoded = {};
  let header = null;
  let lastLogTime = 0n;
  let dataEnd = false;
  let footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Header") header = r;
    else if (r.type === "Schema") schemas.set(r.id, r);
    else if (r.type === "Channel") channels.set(r.id, r);
    else if (r.type === "DataEnd") dataEnd = true;
    else if (r.type === "Footer") footer = true;
    else if (r.type === "Message") {
      const channel = channels.get(r.channelId);
      if (!channel) throw new Error(`message on channel ${r.channelId} before its Channel record`);
      let decoder = decoders.get(channel.id);
      if (!decoder) {
        const schema = schemas.get(channel.schemaId);
        if (!schema || schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr")
          throw new Error(`channel ${channel.topic}: not omgidl/cdr`);
        decoder = new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data)));
        decoders.set(channel.id, decoder);
      }
      bump(counts, channel.topic);
      const kind = (r.data[0] << 8) | r.data[1];
      (encapsulations[channel.topic] = encapsulations[channel.topic] || new Set()).add(kind);
      const message = { log_time: r.logTime.toString(), publish_time: r.publishTime.toString() };
      try {
        message.value = plain(decoder.readMessage(r.data));
      } catch (e) {
        message.error = String(e && e.message ? e.message : e);
        const u = (undecoded[channel.topic] = undecoded[channel.topic] || { count: 0, first_error: message.error });
        u.count += 1;
      }
      (messages[channel.topic] = messages[channel.topic] || []).push(message);
      if (r.logTime > lastLogTime) lastLogTime = r.logTime;
    }
  }
  out.header = header && { profile: header.profile, library: header.library };
  out.stream = {
    counts,
    done: stream.done(),
    bytes_remaining: stream.bytesRemaining(),
    data_end: dataEnd,
    footer,
    last_log_time: lastLogTime.toString(),
  };
  out.encapsulations = Object.fromEntries(Object.entries(encapsulations).map(([t, s]) => [t, [...s]]));
  out.messages = messages;
  out.undecoded = undecoded;

  if (!flags.includes("--no-index")) {
    const handle = await fs.promises.open(path, "r");
    try {
      const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
      const indexed = {};
      let ordered = true;
      let previous = 0n;
      for await (const m of reader.readMessages({ validateCrcs: true })) {
        bump(indexed, reader.channelsById.get(m.channelId).topic);
        if (m.logTime < previous) ordered = false;
        previous = m.logTime;
      }
      const statistics = {};
      for (const [id, n] of reader.statistics.channelMessageCounts) statistics[reader.channelsById.get(id).topic] = Number(n);
      out.indexed = {
        counts: indexed,
        statistics,
        message_count: Number(reader.statistics.messageCount),
        chunks: reader.chunkIndexes.length,
        ordered,
      };
    } finally {
      await handle.close();
    }
  }
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch((e) => {
  process.stderr.write(`mcap_check: ${e && e.stack ? e.stack : e}\n`);
  process.exit(1);
});
