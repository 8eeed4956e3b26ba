"""Opens DIR/frames.xdmf with each of ParaView's XDMF readers and checks what each reads, frame by
frame, against DIR/frames.h5 read with h5py: every block's point and cell counts, its array
names, the grains' positions and every array's values.

usage: pvbatch paraview_readers.py DIR

Run by pvbatch (ParaView's Python); exits 1 and prints what is wrong otherwise. The expected
blocks come from frames.h5 alone: the grains (one vertex per grain, the per-grain datasets), the
walls, the contact points and the wall contacts (one vertex per row of the frame), and the
contact network (one line per pair of the frame over the grains' centres, the rows' values as
cell data). Arrays are those of a width XDMF draws (1, 3, 6 or 9 values).
"""
import os
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview.simple import XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT
from vtk.numpy_interface import dataset_adapter

problems = []


def expect(condition, message):
    if not condition:
        problems.append(message)
    return condition


DRAWN = (1, 3, 6, 9)


def width(dataset, per_frame):
    return int(np.prod(dataset.shape[2 if per_frame else 1:], dtype=np.int64))


def element_arrays(group, elements, geometry):
    """{name: (values of frame k -> array)} of a group of one block per grain or wall."""
    arrays = {}
    for name, data in group.items():
        if name == geometry or data.dtype.kind not in "iuf":
            continue
        per_frame = data.maxshape[0] is None
        if data.shape[1 if per_frame else 0] != elements or width(data, per_frame) not in DRAWN:
            continue
        arrays[name] = (lambda k, d=data, p=per_frame: d[k] if p else d[()])
    return arrays


def row_arrays(group):
    arrays = {}
    for name, data in group.items():
        if name in ("point", "pair_row", "frame_start", "frame_count"):
            continue
        if data.dtype.kind in "iuf" and width(data, False) in DRAWN:
            arrays[name] = data
    return arrays


COLLECTIONS = ("grains", "walls", "contacts", "contact_network", "wall_contacts")


def rows_of(frames, group, k):
    first = int(frames[group + "/frame_start"][k])
    return slice(first, first + int(frames[group + "/frame_count"][k]))


def collections(frames):
    """The series the XDMF must hold, in its order: a series of contacts only when some frame
    has contact rows, since a frame without rows is left out of it."""
    present = []
    for name in COLLECTIONS:
        if name == "grains":
            present.append(name) if "particles/position" in frames else None
        elif name == "walls":
            present.append(name) if "walls/point" in frames and frames.attrs["wall_count"] else None
        else:
            group = "wall_contacts" if name == "wall_contacts" else "contacts"
            if group in frames and (name != "contact_network" or "particles/position" in frames):
                if np.any(frames[group + "/frame_count"][: len(frames["step"])] > 0):
                    present.append(name)
    return present


def expected_block(frames, name, k):
    """(points, cells, {array: values}, cell data?, point coordinates), or None where frame k
    has no rows of that series."""
    n = int(frames.attrs["particle_count"])
    if name == "grains":
        particles = frames["particles"]
        return (n, n, {a: get(k) for a, get in element_arrays(particles, n, "position").items()},
                False, particles["position"][k])
    if name == "walls":
        w = int(frames.attrs["wall_count"])
        walls = frames["walls"]
        return (w, w, {a: get(k) for a, get in element_arrays(walls, w, "point").items()}, False,
                walls["point"][k])
    group = "wall_contacts" if name == "wall_contacts" else "contacts"
    rows = rows_of(frames, group, k)
    count = rows.stop - rows.start
    if count == 0:
        return None
    values = {a: data[rows] for a, data in row_arrays(frames[group]).items()}
    if name == "contact_network":
        return (n, count, values, True, frames["particles/position"][k])
    return (count, count, values, False, frames[group + "/point"][rows])


def leaves(data):
    """The datasets a reader gave, in order: one per series (the legacy reader and Xdmf3ReaderT
    give a multiblock, Xdmf3ReaderS a multipiece), with the names the reader gave them."""
    if data is None:  # a series without a grid at this time
        return [(None, None)]
    if data.IsA("vtkMultiPieceDataSet"):
        return [(None, data.GetPiece(i)) for i in range(data.GetNumberOfPieces())]
    if data.IsA("vtkMultiBlockDataSet"):
        out = []
        for i in range(data.GetNumberOfBlocks()):
            named = data.GetMetaData(i).Get(data.NAME()) if data.HasMetaData(i) else None
            inner = leaves(data.GetBlock(i))
            out += [(named if len(inner) == 1 else n, d) for n, d in inner]
        return out
    return [(None, data)]


def check(reader_name, make, xdmf, frames):
    reader = make(xdmf)
    times = list(frames["time"][: len(frames["step"])])
    offered = list(reader.TimestepValues) if len(times) > 1 else times
    expect(offered == times, f"{reader_name}: time steps {offered} are not /time {times}")
    series = collections(frames)
    for k, time in enumerate(times):
        reader.UpdatePipeline(time)
        read = leaves(servermanager.Fetch(reader))
        # The legacy reader gives every series, without a block where one has no grid at this
        # time; the Xdmf3 readers give only the series with a grid at this time.
        expected = {name: expected_block(frames, name, k) for name in series}
        timely = [name for name in series if expected[name] is not None]
        names = series if len(read) == len(series) else timely
        if not expect(len(read) == len(names), f"{reader_name}, frame {k}: {len(read)} blocks, "
                      f"frames.h5 has the series {timely} at this time"):
            continue
        for name, (named, dataset) in zip(names, read):
            where = f"{reader_name}, frame {k}, {name}"
            expect(named in (None, name), f"{where}: the block is named {named}")
            if expected[name] is None:
                continue
            if not expect(dataset is not None, f"{where}: no block"):
                continue
            points, cells, arrays, cell_data, coordinates = expected[name]
            block = dataset_adapter.WrapDataObject(dataset)
            expect(block.GetNumberOfPoints() == points and block.GetNumberOfCells() == cells,
                   f"{where}: {block.GetNumberOfPoints()} points and {block.GetNumberOfCells()} "
                   f"cells, frames.h5 has {points} and {cells}")
            held = block.CellData if cell_data else block.PointData
            expect(sorted(held.keys()) == sorted(arrays),
                   f"{where}: arrays {sorted(held.keys())}, frames.h5 has {sorted(arrays)}")
            if block.GetNumberOfPoints() == points:
                expect(np.array_equal(np.asarray(block.Points), coordinates),
                       f"{where}: the points are not frames.h5's")
            for array, values in arrays.items():
                if array in held.keys():
                    got = np.asarray(held[array]).reshape(values.shape)
                    if width(values, False) == 9:
                        # The readers take an XDMF tensor's nine values column by column.
                        got = got.reshape(-1, 3, 3).transpose(0, 2, 1).reshape(values.shape)
                    expect(np.array_equal(got, values), f"{where}: {array} is not frames.h5's")


def main(directory):
    xdmf = os.path.join(directory, "frames.xdmf")
    readers = {
        "XDMF Reader": lambda f: XDMFReader(FileNames=[f]),
        "Xdmf3ReaderS": lambda f: Xdmf3ReaderS(FileName=[f]),
        "Xdmf3ReaderT": lambda f: Xdmf3ReaderT(FileName=[f]),
    }
    with h5py.File(os.path.join(directory, "frames.h5"), "r") as frames:
        count = len(frames["step"])
        expect(count > 0, "no frame")
        for name, make in readers.items():
            check(name, make, xdmf, frames)
    for problem in problems:
        print(problem)
    print(f"paraview_readers: {len(readers)} readers, {count} frames, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
