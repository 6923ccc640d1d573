#!/usr/bin/env python3
"""Synthesises timelines/music.flac, the soundtrack of timelines/music.yaml (no recorded music).

Eight seconds at 120 BPM, 16 kHz mono: a kick drum on every beat (a 150 -> 45 Hz sweep), a
closed hi-hat on the off-beats (decaying noise above 4 kHz), and a bass line of two-second notes
(A1 D2 F2 E2 as plucked sines). Deterministic: the noise comes from a seeded generator.
Needs python3 and the flac tool (`apt-get install flac`):  python3 scripts/make-music.py
"""
import math
import os
import random
import struct
import subprocess
import sys
import tempfile
import wave

RATE = 16000
SECONDS = 8.0
BEAT = 0.5  # seconds (120 BPM)

def kick(t):
    if t < 0 or t > 0.35:
        return 0.0
    # The phase of a sine whose frequency falls exponentially from 150 to 45 Hz.
    f0, f1, k = 150.0, 45.0, 30.0
    phase = 2 * math.pi * (f1 * t + (f0 - f1) * (1 - math.exp(-k * t)) / k)
    return 0.9 * math.sin(phase) * math.exp(-9 * t)

def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "timelines", "music.flac")
    rng = random.Random(14)
    n = int(RATE * SECONDS)
    samples = [0.0] * n
    notes = [55.0, 73.42, 87.31, 82.41]  # A1 D2 F2 E2
    hp_prev_in = hp_prev_out = 0.0
    for i in range(n):
        t = i / RATE
        beat_t = t % BEAT
        v = kick(beat_t)
        # Hi-hat: white noise, high-passed twice (one-pole), on the off-beat.
        noise = rng.uniform(-1, 1)
        hp = 0.97 * (hp_prev_out + noise - hp_prev_in)
        hp_prev_in, hp_prev_out = noise, hp
        off = (t - BEAT / 2) % BEAT
        if t >= BEAT / 2 and off < 0.08:
            v += 0.35 * hp * math.exp(-40 * off)
        note = notes[int(t // 2) % len(notes)]
        nt = t % 2.0
        v += 0.3 * math.sin(2 * math.pi * note * 2 * t) * math.exp(-1.2 * nt) * min(1.0, nt / 0.01)
        samples[i] = max(-1.0, min(1.0, v * 0.8))
    with tempfile.TemporaryDirectory() as tmp:
        wav = os.path.join(tmp, "music.wav")
        with wave.open(wav, "wb") as w:
            w.setnchannels(1)
            w.setsampwidth(2)
            w.setframerate(RATE)
            w.writeframes(b"".join(struct.pack("<h", int(round(s * 32767))) for s in samples))
        subprocess.run(["flac", "--silent", "--best", "--force", "-o", out, wav], check=True)
    print(out, os.path.getsize(out), "bytes")

if __name__ == "__main__":
    sys.exit(main())
