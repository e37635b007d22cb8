# cfm: the output of a run opens in ParaView's own readers (pvbatch), with the
# arrays a user colours by. Usage: pvbatch paraview_open.py OUTPUT_DIR
# Reads bulk and interfaces (.pvd, or .xdmf of HDF5 frames) at their last frame
# and checks the counts against summary.json; renders nothing (no X server needed).
import json
import os
import sys

from paraview.simple import PVDReader, Xdmf3ReaderS, servermanager

out = sys.argv[1]
summary = json.load(open(out + "/summary.json"))
failures = []


def last_frame(name):
    # The series as written: VTU (.pvd, pieces through .pvtu) or HDF5 (.xdmf).
    if os.path.exists(out + "/" + name + ".pvd"):
        reader = PVDReader(FileName=out + "/" + name + ".pvd")
    else:
        reader = Xdmf3ReaderS(FileName=[out + "/" + name + ".xdmf"])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues)
    reader.UpdatePipeline(times[-1])
    return servermanager.Fetch(reader), times


def arrays(data):
    pd, cd = data.GetPointData(), data.GetCellData()
    return ([pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())],
            [cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())])


bulk, times = last_frame("bulk")
point_arrays, cell_arrays = arrays(bulk)
print("bulk: %d frames, %d points, %d cells, point arrays %s, cell arrays %s"
      % (len(times), bulk.GetNumberOfPoints(), bulk.GetNumberOfCells(), point_arrays, cell_arrays))
if bulk.GetNumberOfCells() != summary["mesh"]["cells"]:
    failures.append("bulk cells %d != summary %d" % (bulk.GetNumberOfCells(), summary["mesh"]["cells"]))
for a in ["displacement", "velocity"]:
    if a not in point_arrays:
        failures.append("bulk: no point array " + a)
for a in ["stress_xx_yy_xy", "strain_xx_yy_gxy", "region"]:
    if a not in cell_arrays:
        failures.append("bulk: no cell array " + a)
if len(times) < 2:
    failures.append("bulk has %d frames" % len(times))

faces, _ = last_frame("interfaces")
point_arrays, _ = arrays(faces)
broken = faces.GetPointData().GetArray("broken")
n_broken = sum(1 for i in range(faces.GetNumberOfPoints()) if broken and broken.GetValue(i) > 0.5)
print("interfaces: %d points, %d lines, arrays %s, broken points %d (summary: %d)"
      % (faces.GetNumberOfPoints(), faces.GetNumberOfCells(), point_arrays, n_broken,
         summary["interfaces"]["broken"]))
if faces.GetNumberOfPoints() != summary["interfaces"]["total"]:
    failures.append("interface points %d != summary %d"
                    % (faces.GetNumberOfPoints(), summary["interfaces"]["total"]))
for a in ["opening", "slip", "normal_traction", "shear_traction", "damage", "broken"]:
    if a not in point_arrays:
        failures.append("interfaces: no array " + a)
if n_broken != summary["interfaces"]["broken"]:
    failures.append("broken points in the last frame %d != summary %d"
                    % (n_broken, summary["interfaces"]["broken"]))

for f in failures:
    print("FAIL: " + f)
print("%d passed, %d failed" % (1 if not failures else 0, 1 if failures else 0))
sys.exit(1 if failures else 0)
