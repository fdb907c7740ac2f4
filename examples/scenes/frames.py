#!/usr/bin/python3
"""Frame sequences of the scenes like the seed paper's Figs. 3, 5 and 7: the fluid speed in a
vertical slice (from the run's own VTK output, read with Debian's VTK, python3-vtk9, off-screen)
and the spheres cut by the slice (from the run's sphere dump), rendered with matplotlib to
frames/SCENE.png (one panel per frame) and frames/SCENE.STEP.png (each frame on its own). For
sediment64 a row of 3D views of all the spheres above the slices (Fig. 7): a window of one box
width around the cluster's centroid, the spheres coloured by the layer of the array they
started in, so that the mixing of the layers shows the swirls.
  frames.py settling [material ...] | dkt | sediment64 [TAG]   [--frames N]   (default N = 8)"""
import glob
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from scene_tools import out_path, read_dump, timestep

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:    # pragma: no cover - python3-vtk9 is installed by scripts/setup-debian.sh
    vtk = None


def read_pvti(path):
    """(speed[z, y, x], origin, spacing) of the velocity cell data of a .pvti"""
    reader = vtk.vtkXMLPImageDataReader()
    reader.SetFileName(path)
    reader.Update()
    img = reader.GetOutput()
    ext = img.GetExtent()
    n = (ext[1] - ext[0], ext[3] - ext[2], ext[5] - ext[4])
    vel = vtk_to_numpy(img.GetCellData().GetArray("velocity")).reshape(n[2], n[1], n[0], 3)
    return np.linalg.norm(vel, axis=3), img.GetOrigin(), img.GetSpacing()


def series(prefix):
    """[(step, path)] of prefix.STEP.pvti in the output directory, by step"""
    found = []
    for p in glob.glob(out_path(f"{prefix}.*.pvti")):
        m = re.search(r"\.(\d+)\.pvti$", p)
        if m and os.path.basename(p) == f"{prefix}.{m.group(1)}.pvti":
            found.append((int(m.group(1)), p))
    return sorted(found)


def sphere_mesh(n=10):
    """unit sphere surface, (x, y, z) of an n x n mesh"""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n), np.linspace(0, np.pi, n))
    return np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)


def draw_spheres3d(ax, rows, layer_of, box_xy, title):
    """the spheres of one dump frame in a 3D view: a window of one box width in height around
    their centroid, each sphere coloured by layer_of[id]"""
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    mx, my, mz = sphere_mesh()
    zc = rows[:, 5].mean()
    half = 0.5 * box_xy
    for row in rows:
        r = row[2]
        ax.plot_surface(100 * (row[3] + r * mx), 100 * (row[4] + r * my), 100 * (row[5] + r * mz),
                        color=colours[layer_of[int(row[0])] % len(colours)], linewidth=0,
                        shade=True, rstride=1, cstride=1)
    ax.set_xlim(0, 100 * box_xy)
    ax.set_ylim(0, 100 * box_xy)
    ax.set_zlim(100 * (zc - half), 100 * (zc + half))
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=15, azim=-60)
    ax.set_title(title, fontsize=9)
    ax.tick_params(labelsize=6)
    ax.set_xlabel("x (cm)", fontsize=7)
    ax.set_zlabel("z (cm)", fontsize=7)


def render(scene, prefix, dump, log, y_slice, nframes, label, views3d=False):
    files = series(prefix)
    if not files:
        print(f"frames: no {prefix}.*.pvti in {out_path('')} (run with -var frames 0.1)")
        return None
    spheres = read_dump(dump)
    dt = timestep(log)
    pick = np.unique(np.linspace(0, len(files) - 1, min(nframes, len(files))).round().astype(int))
    chosen = [files[k] for k in pick]
    speeds = [read_pvti(p) for _, p in chosen]
    vmax = max(np.percentile(s[0], 99.9) for s in speeds)
    speed0, origin, spacing = speeds[0]
    aspect = speed0.shape[0] / speed0.shape[2]    # height / width of the slice
    tall = aspect > 2.0
    ncol = min(8 if tall else 4, len(chosen))
    nrow = (len(chosen) + ncol - 1) // ncol
    pw = 1.5 if tall else 3.0    # panel width (inches)
    if views3d:    # a row of 3D views above each row of slices
        pw = max(pw, 2.0)
        fig = plt.figure(figsize=(ncol * pw + 1.5, nrow * (pw * aspect + 0.7 + pw + 0.4) + 0.6))
        grid = fig.add_gridspec(2 * nrow, ncol, height_ratios=[pw + 0.4, pw * aspect + 0.7] * nrow)
        axs = np.array([[fig.add_subplot(grid[2 * i + 1, k]) for k in range(ncol)]
                        for i in range(nrow)])
        axs3d = [fig.add_subplot(grid[2 * i, k], projection="3d")
                 for i in range(nrow) for k in range(ncol)]
        first = spheres[min(spheres)]
        heights = np.sort(np.unique(np.round(first[:, 5] / (2 * first[0, 2]))))
        layer_of = {int(row[0]): int(np.searchsorted(heights, round(row[5] / (2 * first[0, 2]))))
                    for row in first}
        box_xy = origin[0] + speed0.shape[2] * spacing[0]    # the far wall of the cells
    else:
        fig, axs = plt.subplots(nrow, ncol,
                                figsize=(ncol * pw + 1.5, nrow * (pw * aspect + 0.7) + 0.6),
                                squeeze=False)
    os.makedirs(out_path("frames"), exist_ok=True)
    for ax, (step, _), (speed, origin, spacing) in zip(axs.flat, chosen, speeds):
        j = int(round((y_slice - origin[1]) / spacing[1] - 0.5))
        j = min(max(j, 0), speed.shape[1] - 1)
        nx, nz = speed.shape[2], speed.shape[0]
        extent = [100 * origin[0], 100 * (origin[0] + nx * spacing[0]),
                  100 * origin[2], 100 * (origin[2] + nz * spacing[2])]
        for target in (ax, None):
            if target is None:
                f1, target = plt.subplots(figsize=(4, 4 * aspect + 0.4))
            im = target.imshow(speed[:, j, :], origin="lower", extent=extent, cmap="viridis",
                               vmin=0, vmax=vmax, interpolation="nearest")
            sstep = min(spheres, key=lambda s: abs(s - step))
            for row in spheres[sstep]:
                r, y = row[2], row[4]
                if abs(y - y_slice) < r:
                    rc = np.sqrt(r * r - (y - y_slice) ** 2)
                    target.add_patch(plt.Circle((100 * row[3], 100 * row[5]), 100 * rc,
                                                color="white", lw=0.8, fill=False))
            target.set_title(f"t = {step * dt:.2f} s", fontsize=9)
            target.set_xlabel("x (cm)", fontsize=8)
            target.set_ylabel("z (cm)", fontsize=8)
            target.tick_params(labelsize=7)
            if target is not ax:
                f1.colorbar(im, ax=target, label="fluid speed (m/s)")
                f1.tight_layout()
                f1.savefig(out_path(f"frames/{scene}.{step}.png"), dpi=100)
                plt.close(f1)
    if views3d:
        for ax3, (step, _) in zip(axs3d, chosen):
            sstep = min(spheres, key=lambda s: abs(s - step))
            draw_spheres3d(ax3, spheres[sstep], layer_of, box_xy, f"t = {step * dt:.2f} s")
        for ax3 in axs3d[len(chosen):]:
            ax3.axis("off")
    for ax in list(axs.flat)[len(chosen):]:
        ax.axis("off")
    fig.colorbar(im, ax=axs, label="fluid speed (m/s)", shrink=0.8)
    fig.suptitle(f"{label}: fluid speed in the plane y = {100 * y_slice:.2f} cm, spheres cut by it",
                 fontsize=10, wrap=True)
    path = out_path(f"frames/{scene}.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"frames: {path} ({len(chosen)} frames) and frames/{scene}.STEP.png")
    return path


def main():
    args = sys.argv[1:]
    nframes = 8
    if "--frames" in args:
        k = args.index("--frames")
        nframes = int(args[k + 1])
        del args[k:k + 2]
    if vtk is None:
        raise SystemExit("frames: python3-vtk9 is not installed (apt-get install python3-vtk9)")
    scene = args[0] if args else "settling"
    if scene == "settling":
        for m in args[1:] or ["pvc", "teflon", "steel", "brass"]:
            render(f"settling_neutral.{m}", f"flow.{m}", f"spheres.{m}.dump",
                   f"log.settling_neutral.{m}", 0.0205, nframes,
                   f"Sec. 3.1, {m} sphere onto a neutrally buoyant one")
    elif scene == "dkt":
        render("dkt", "dkt", "spheres.dkt.dump", "log.dkt", 0.0254, nframes,
               "Sec. 3.2, drafting, kissing, tumbling")
    elif scene == "sediment64":
        tag = args[1] if len(args) > 1 else "sediment64"
        # the plane through the second row of the array (y = 4 d in the default box)
        spheres = read_dump(f"spheres.{tag}.dump")
        ys = np.sort(spheres[min(spheres)][:, 4])
        render(tag, tag, f"spheres.{tag}.dump", f"log.{tag}", ys[16:32].mean(), nframes,
               "Sec. 3.3, 64 brass spheres (above: all of them, coloured by starting layer)",
               views3d=True)
    else:
        raise SystemExit(f"frames: unknown scene {scene}")


if __name__ == "__main__":
    main()
