// Opens an MCAP file with npm's @mcap/core McapIndexedReader (summary, chunk indexes, message
// indexes): what the recording readers share.
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";

/// Returns { reader, close }.
export async function openIndexed(file) {
  const handle = await open(file, "r");
  const size = (await handle.stat()).size;
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = Buffer.alloc(Number(length));
      await handle.read(buf, 0, Number(length), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  return { reader, close: () => handle.close() };
}
