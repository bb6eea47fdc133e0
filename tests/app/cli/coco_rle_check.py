#!/usr/bin/env python3
"""An independent reader of a COCO annotations file: decodes every compressed RLE ("counts" string with "size")
from the format's published definition (each count from the fourth on is a difference from the count two before,
written in 5-bit groups, least significant first, 48 + group, 0x20 = more groups follow, 0x10 of the last = sign),
and checks each annotation's area and bbox against its decoded mask. Prints one JSON line of totals; exits 1 on the
first mismatch (with a message) and 2 on a malformed file."""
import json
import sys


def decode_counts(text):
    counts, p = [], 0
    while p < len(text):
        x, k, more = 0, 0, True
        while more:
            c = ord(text[p]) - 48
            if c < 0 or c > 63:
                raise ValueError("character outside the alphabet at %d" % p)
            x |= (c & 0x1F) << (5 * k)
            more = bool(c & 0x20)
            p += 1
            k += 1
            if not more and (c & 0x10):
                x |= -1 << (5 * k)
            if more and p >= len(text):
                raise ValueError("unfinished group")
        if len(counts) > 2:
            x += counts[-2]
        counts.append(x)
    return counts


def mask_stats(rle):
    h, w = rle["size"]
    counts = decode_counts(rle["counts"])
    if sum(counts) != h * w:
        raise ValueError("runs cover %d pixels, the mask has %d" % (sum(counts), h * w))
    area, pos = 0, 0
    x0, y0, x1, y1 = w, h, -1, -1
    for i, n in enumerate(counts):
        if i % 2 == 1 and n > 0:
            area += n
            for q in (pos, pos + n - 1):
                u, v = divmod(q, h)
                x0, x1 = min(x0, u), max(x1, u)
            if pos // h != (pos + n - 1) // h:
                y0, y1 = 0, h - 1
            else:
                y0, y1 = min(y0, pos % h), max(y1, (pos + n - 1) % h)
        pos += n
    box = [x0, y0, x1 - x0 + 1, y1 - y0 + 1] if area else [0, 0, 0, 0]
    return area, box


def main():
    try:
        coco = json.load(open(sys.argv[1]))
        images = {i["id"]: i for i in coco["images"]}
        checked = amodal = 0
        for a in coco["annotations"]:
            img = images[a["image_id"]]
            if a["segmentation"]["size"] != [img["height"], img["width"]]:
                print("annotation %d: mask size %s is not its image's" % (a["id"], a["segmentation"]["size"]))
                return 1
            area, box = mask_stats(a["segmentation"])
            if area != a["area"] or box != a["bbox"]:
                print("annotation %d: decoded area %d box %s, the file says %d %s" % (a["id"], area, box, a["area"], a["bbox"]))
                return 1
            if "amodal_segmentation" in a:
                amodal_area, amodal_box = mask_stats(a["amodal_segmentation"])
                if amodal_area != a["amodal_area"] or amodal_box != a["amodal_bbox"]:
                    print("annotation %d: amodal mask disagrees with its area or box" % a["id"])
                    return 1
                amodal += 1
            checked += 1
    except (KeyError, ValueError, TypeError, json.JSONDecodeError) as e:
        print("malformed: %s" % e)
        return 2
    print(json.dumps({"annotations": checked, "amodal": amodal, "images": len(images)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
