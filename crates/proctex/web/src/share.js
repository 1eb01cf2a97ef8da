// The document in the URL fragment: raw DEFLATE (the browser's CompressionStream), then
// base64url. The fragment never reaches the server.

async function pipe(bytes, stream) {
  const out = new Response(new Blob([bytes]).stream().pipeThrough(stream));
  return new Uint8Array(await out.arrayBuffer());
}

export async function encodeShare(text) {
  const z = await pipe(new TextEncoder().encode(text), new CompressionStream('deflate-raw'));
  let s = '';
  for (const b of z) s += String.fromCharCode(b);
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

export async function decodeShare(frag) {
  const b64 = frag.replace(/-/g, '+').replace(/_/g, '/');
  const bin = atob(b64 + '==='.slice((b64.length + 3) % 4));
  const bytes = Uint8Array.from(bin, (c) => c.charCodeAt(0));
  if (bytes.length > 1 << 20) throw new Error('share link too long');
  const raw = await pipe(bytes, new DecompressionStream('deflate-raw'));
  if (raw.length > 256 * 1024) throw new Error('shared document too large');
  return new TextDecoder().decode(raw);
}
