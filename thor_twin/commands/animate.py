"""thor-twin animate: the dummy, seat and harness of a test bag in the sagittal plane over time."""
from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser(
        "animate", help="animate a test bag: dummy, seat and harness in the sagittal plane (GIF, MP4, HTML)",
        description="Re-simulate the bag's test (its test spec, effects, parameters, lab seed, replaying "
                    "its own rig input) to get the segment tracks — a bag holds channels, not body "
                    "tracks — and draw the dummy, seat and harness over time with the rig input and a "
                    "chosen channel beside it. FILE: .gif, .mp4 (needs imageio-ffmpeg) or .html (a "
                    "self-contained SVG player, no network).")
    p.add_argument("bag", metavar="BAG", help="test bag (rosbag2 folder)")
    p.add_argument("--out", required=True, metavar="FILE", help="output .gif, .mp4 or .html")
    p.add_argument("--channel", metavar="CODE", default=None,
                   help="channel shown beside the dummy (default 11HEAD0000THACX0)")
    p.add_argument("--fps", type=float, default=20, help="playback frames per second (default 20)")
    p.add_argument("--frames", type=int, default=80,
                   help="frames, evenly spaced over the test (default 80)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing FILE")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..animate import animate_bag

    anim = animate_bag(args.bag, args.out, channel=args.channel, fps=args.fps, frames=args.frames,
                       overwrite=args.overwrite)
    dev = (f"; re-simulated {anim.channel['code']} departs from the bag by "
           f"{anim.replay_deviation * 100:.3g} % of its peak" if anim.replay_deviation is not None else "")
    print(f"wrote {args.out}: {anim.n_frames} frames of {anim.title}, "
          f"{anim.t[0] * 1e3:.0f}..{anim.t[-1] * 1e3:.0f} ms at {args.fps:g} fps; tracks re-simulated{dev}")
    return 0
