#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora (tests/fuzz/corpus/TARGET/) from the real files in
../shared/data and the project's own: small files of every encoding each reader knows, so that
libFuzzer starts from inputs that reach deep into the parsers.  python3 tests/fuzz/make_corpus.py"""
import os, struct, sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, '..', '..'))
shared = os.path.normpath(os.path.join(root, '..', 'shared', 'data'))
out = os.path.join(here, 'corpus')

def put(target, name, data):
    os.makedirs(os.path.join(out, target), exist_ok=True)
    with open(os.path.join(out, target, name), 'wb') as f:
        f.write(data if isinstance(data, bytes) else data.encode())

def pcd_header(fields, sizes, types, width, height, data, viewpoint='0 0 0 1 0 0 0'):
    return ('# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\n'
            'WIDTH %d\nHEIGHT %d\nVIEWPOINT %s\nPOINTS %d\nDATA %s\n' % (
                ' '.join(fields), ' '.join(map(str, sizes)), ' '.join(types), ' '.join('1' * len(fields)),
                width, height, viewpoint, width * height, data)).encode()

def lzf_literals(raw):
    """LZF as literal runs only (control bytes 0..31: that many plus one bytes follow): valid LZF."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)

def pcd_seeds():
    pts = [(0.1 * i, -0.05 * i, 1.0 + 0.01 * i, 0.2 + 0.1 * i) for i in range(6)]
    fields, sizes, types = ['x', 'y', 'z', 'intensity'], [4] * 4, ['F'] * 4
    put('pcd', 'ascii.pcd', pcd_header(fields, sizes, types, 6, 1, 'ascii') +
        ''.join('%g %g %g %g\n' % p for p in pts).encode())
    put('pcd', 'binary.pcd', pcd_header(fields, sizes, types, 6, 1, 'binary') +
        b''.join(struct.pack('<4f', *p) for p in pts))
    planar = b''.join(struct.pack('<6f', *[p[k] for p in pts]) for k in range(4))
    packed = lzf_literals(planar)
    put('pcd', 'binary_compressed.pcd', pcd_header(fields, sizes, types, 6, 1, 'binary_compressed') +
        struct.pack('<II', len(packed), len(planar)) + packed)
    nan = float('nan')
    organised = [(0.1, 0.2, 1.0), (nan, nan, nan), (0.3, 0.1, 1.2), (0.2, 0.2, 0.9)]
    put('pcd', 'organised.pcd', pcd_header(['x', 'y', 'z'], [4] * 3, ['F'] * 3, 2, 2, 'binary', '1 2 3 1 0 0 0') +
        b''.join(struct.pack('<3f', *p) for p in organised))
    rgb = pcd_header(['x', 'y', 'z', 'rgb', 'normal_x', 'normal_y', 'normal_z'], [4] * 7, ['F', 'F', 'F', 'U', 'F', 'F', 'F'], 2, 1, 'ascii')
    put('pcd', 'rgb_normals.pcd', rgb + b'0 0 1 16711680 0 0 1\n1 0 1 65280 0 1 0\n')
    for name in ('bun0.pcd', 'bun4.pcd'):  # real headers, the first points
        lines = open(os.path.join(shared, 'pcl_bunny', name), 'rb').read().split(b'\n')
        head = [l for l in lines[:12] if not l.startswith(b'WIDTH') and not l.startswith(b'POINTS')]
        data_at = next(i for i, l in enumerate(head) if l.startswith(b'DATA'))
        body = lines[12:20] if len(lines) > 20 else []
        head = head[:data_at] + [b'WIDTH %d' % len(body), b'POINTS %d' % len(body)] + head[data_at:]
        put('pcd', name, b'\n'.join(head + body) + b'\n')

def ply_seeds():
    verts = [(0, 0, 0, 0.5), (1, 0, 0, 0.6), (0, 1, 0, 0.7), (1, 1, 0.1, 0.8)]
    head = ('ply\nformat %s 1.0\ncomment seed\nelement vertex 4\nproperty float x\nproperty float y\n'
            'property float z\nproperty float intensity\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n')
    put('ply', 'ascii.ply', (head % 'ascii') + ''.join('%g %g %g %g\n' % v for v in verts) + '3 0 1 2\n4 1 3 2 0\n')
    body = b''.join(struct.pack('<4f', *v) for v in verts) + struct.pack('<B3i', 3, 0, 1, 2) + struct.pack('<B4i', 4, 1, 3, 2, 0)
    put('ply', 'binary.ply', (head % 'binary_little_endian').encode() + body)
    rich = ('ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n'
            'property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n'
            'element camera 1\nproperty double k\nend_header\n').encode()
    put('ply', 'normals_colors.ply', rich + struct.pack('<6f3B', 0, 0, 1, 0, 0, 1, 255, 0, 0) +
        struct.pack('<6f3B', 1, 0, 1, 0, 1, 0, 0, 255, 0) + struct.pack('<d', 1.5))

def threedtk_seeds():
    lines = open(os.path.join(shared, '3dtk_corridor', 'scan000.3d')).read().split('\n')
    put('threedtk', 'scan000.3d', '\n'.join(lines[:12]) + '\n')
    put('threedtk', 'remission.3d', '100 20 300 0.5\n-50 10 250 0.25\n0 0 0 0\n')
    for k in range(3):
        name = 'scan%03d.pose' % k
        put('pose', name, open(os.path.join(shared, '3dtk_corridor', name), 'rb').read())

def file_seeds():
    room_a = os.path.join(root, 'tests', 'data', 'sessions', 'room_a')
    put('poses_json', 'room_a.json', open(os.path.join(room_a, 'poses.json'), 'rb').read())
    put('summary_json', 'room_a.json', open(os.path.join(room_a, 'summary.json'), 'rb').read())
    put('grid_yaml', 'room_a.yaml', open(os.path.join(room_a, 'grid.yaml'), 'rb').read())
    put('grid_yaml', 'spaced.yaml', 'image: grid.png\nresolution:  0.1\norigin: [ -3.5 ,2, 0]\n')
    # journal_begin/*.json (the first lines of two sessions' journal.jsonl) and
    # checkpoint/two_images.json are kept as they are: the resume.json of `station explore --world
    # tests/data/worlds/two_rooms.obj --max-scans 2` (the mission's checkpoint after two images).
    put('command_body', 'override.json', '\x00{"x": 6.5, "y": 3.0, "yaw": 90}')
    put('command_body', 'door.json', '\x01{"id": 2, "approve": true}')
    put('command_body', 'bad.json', '\x00{"x": 1e309, "y": "\xff", "yaw": [1, {"a": null}]}')
    robots = os.path.join(root, 'assets', 'robots')
    for name in sorted(os.listdir(robots)):
        put('robot_yaml', name, open(os.path.join(robots, name), 'rb').read())
    put('robot_yaml', 'rosi-devices.yaml', b'name: "rosi"\nrosi:\n  lms:\n    port: /dev/ttyUSB0\n    baud: 500000\n'
        b'    resolution_deg: 1\n    reflectivity: true\n  unit:\n    port: /dev/ttyUSB1\n    kind: index\n'
        b'  beta_step_deg: 1\n  calibration_file: no-such-mount.yaml\n')

def lms_crc(data):
    crc, previous = 0, 0
    for b in data:
        crc = (((crc & 0x7FFF) << 1) ^ 0x8005) if crc & 0x8000 else (crc << 1) & 0xFFFF
        crc ^= b | (previous << 8)
        previous = b
    return crc

def lms_telegram(address, body):
    head = bytes([0x02, address]) + struct.pack('<H', len(body)) + bytes(body)
    return head + struct.pack('<H', lms_crc(head))

def lms_seeds():
    # A scan of 361 values (180 deg at 0.5 deg) with flags and no-measurement codes, the replies
    # to a mode and a variant switch, and a stream with an ACK, garbage and a broken copy.
    values = [500 + 20 * i for i in range(361)]
    values[7], values[9] = 0x1FFF, 1234 | 0x8000
    scan = lms_telegram(0x80, [0xB0, 361 & 0xFF, (361 >> 8) | 0x40] + list(struct.pack('<361H', *values)) + [0x10])
    put('lms_telegram', 'scan361.bin', scan)
    put('lms_telegram', 'mode_reply.bin', lms_telegram(0x80, [0xA0, 0x00, 0x10]))
    # Ranges with remission (0xC4): 5 values, remission of values 2 .. 4 (1-based).
    ranged = [0xC4, 5, 0x40] + list(struct.pack('<5H', 900, 1900, 2900, 3900, 4900))
    put('lms_telegram', 'remission_reply.bin', lms_telegram(0x80, ranged + [3, 0, 2, 0, 4, 0, 10, 120, 250, 0x10]))
    put('lms_telegram', 'variant_reply.bin', lms_telegram(0x80, [0xBB, 0x01, 180, 0, 50, 0, 0x10]))
    small = lms_telegram(0x80, [0xB0, 3, 0x40] + list(struct.pack('<3H', 1000, 2000, 3000)) + [0x10])
    broken = bytearray(small); broken[6] ^= 1
    put('lms_telegram', 'stream.bin', b'\x55\x02\x00\xff\xff\x06' + small + bytes(broken) + small[:5] + small[6:] + b'\x15' + small)

if __name__ == '__main__':
    if not os.path.isdir(shared):
        sys.exit('make_corpus.py: no ../shared/data beside the checkout (' + shared + ')')
    pcd_seeds(); ply_seeds(); threedtk_seeds(); file_seeds(); lms_seeds()
    for target in sorted(os.listdir(out)):
        print(target, len(os.listdir(os.path.join(out, target))), 'files')
