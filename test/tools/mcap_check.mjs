#!/usr/bin/env node
// Independent check of an MCAP file with the reference TypeScript reader
// (@mcap/core), for the project's own writer (components/recorder/mcap).
//
//   node test/tools/mcap_check.mjs FILE
//
// Opens FILE with McapIndexedReader (footer, summary and its CRC, chunk
// indexes, message indexes), reads every message (chunk CRCs validated),
// streams the whole file once more with McapStreamReader, checks the Data
// End CRC, and compares the summary Statistics with what was actually read.
// Prints topics, schemas and per-topic counts.
// Exit status: 0 all consistent, 1 inconsistent, 2 unreadable or bad usage.
import { open } from "node:fs/promises";
import { crc32Final, crc32Init, crc32Update } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

const path = process.argv[2];
if (!path || process.argv.length > 3) {
  console.error("usage: node mcap_check.mjs FILE");
  process.exit(2);
}

// IReadable over a file handle (size and positioned reads, in bigint).
function fileReadable(handle, size) {
  return {
    size: async () => size,
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
      if (bytesRead !== buffer.length) {
        throw new Error(`short read at offset ${offset}: ${bytesRead} of ${length} bytes`);
      }
      return buffer;
    },
  };
}

const problems = [];
const problem = (text) => problems.push(text);

async function check() {
  const handle = await open(path, "r");
  try {
    const size = BigInt((await handle.stat()).size);
    const reader = await McapIndexedReader.Initialize({ readable: fileReadable(handle, size) });

    console.log(`file: ${path} (${size} bytes)`);
    console.log(`header: profile="${reader.header.profile}" library="${reader.header.library}"`);
    console.log("schemas:");
    for (const schema of reader.schemasById.values()) {
      console.log(`  ${schema.id}: ${schema.name} [${schema.encoding}] ${schema.data.byteLength} bytes`);
    }

    // Every message through the indexes, in log-time order.
    const counts = new Map();
    let total = 0n;
    let start;
    let end;
    let previous;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      if (!reader.channelsById.has(message.channelId)) {
        problem(`message on channel ${message.channelId}, which the summary does not list`);
      }
      counts.set(message.channelId, (counts.get(message.channelId) ?? 0n) + 1n);
      total += 1n;
      if (previous !== undefined && message.logTime < previous) {
        problem(`messages out of log-time order: ${message.logTime} after ${previous}`);
      }
      previous = message.logTime;
      if (start === undefined || message.logTime < start) start = message.logTime;
      if (end === undefined || message.logTime > end) end = message.logTime;
    }

    console.log("topics:");
    for (const channel of reader.channelsById.values()) {
      const schema = reader.schemasById.get(channel.schemaId);
      console.log(
        `  ${channel.topic}: ${schema ? schema.name : "(no schema)"} ` +
          `[${channel.messageEncoding}] ${counts.get(channel.id) ?? 0n} messages`,
      );
    }
    console.log(`messages: ${total}, chunks: ${reader.chunkIndexes.length}`);

    // The summary's Statistics must match what was read.
    const stats = reader.statistics;
    if (!stats) {
      problem("no Statistics record in the summary");
    } else {
      const expect = (name, actual, stated) => {
        if (actual !== stated) problem(`statistics ${name} is ${stated}, but the file has ${actual}`);
      };
      expect("messageCount", total, stats.messageCount);
      expect("channelCount", reader.channelsById.size, stats.channelCount);
      expect("schemaCount", reader.schemasById.size, stats.schemaCount);
      expect("chunkCount", reader.chunkIndexes.length, stats.chunkCount);
      expect("messageStartTime", start ?? 0n, stats.messageStartTime);
      expect("messageEndTime", end ?? 0n, stats.messageEndTime);
      for (const channel of reader.channelsById.values()) {
        const stated = stats.channelMessageCounts.get(channel.id) ?? 0n;
        expect(`channelMessageCounts[${channel.topic}]`, counts.get(channel.id) ?? 0n, stated);
      }
    }

    // Data End's data_section_crc: every byte before the Data End record.
    if (reader.dataSectionCrc !== undefined) {
      const dataEnd = Number(reader.dataEndOffset);
      const block = new Uint8Array(1 << 20);
      let crc = crc32Init();
      for (let at = 0; at < dataEnd; ) {
        const n = Math.min(block.length, dataEnd - at);
        await handle.read(block, 0, n, at);
        crc = crc32Update(crc, block.subarray(0, n));
        at += n;
      }
      crc = crc32Final(crc);
      if (crc !== reader.dataSectionCrc) {
        problem(`data section CRC is ${reader.dataSectionCrc}, computed ${crc}`);
      }
    }

    // A second, independent pass: the streaming reader over the whole file.
    const stream = new McapStreamReader({ validateCrcs: true });
    stream.append(new Uint8Array(await handle.readFile()));
    let streamed = 0n;
    for (let record; (record = stream.nextRecord()); ) {
      if (record.type === "Message") streamed += 1n;
    }
    if (!stream.done()) problem("the streaming reader did not reach a valid footer");
    if (streamed !== total) problem(`streaming reader found ${streamed} messages, indexed reader ${total}`);
  } finally {
    await handle.close();
  }
}

try {
  await check();
} catch (error) {
  console.error(`mcap_check: ${path}: cannot read: ${error instanceof Error ? error.message : error}`);
  process.exit(2);
}
if (problems.length > 0) {
  for (const text of problems) console.error(`mcap_check: ${path}: ${text}`);
  process.exit(1);
}
console.log("ok");
