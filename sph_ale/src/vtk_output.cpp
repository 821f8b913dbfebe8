#include "sph_ale/vtk_output.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace sph_ale {
namespace {

vtkNew<vtkDoubleArray> scalar_array(const char* name, std::size_t n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return a;
}

vtkNew<vtkDoubleArray> vector_array(const char* name, std::size_t n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return a;
}

template <class Writer>
void finish(Writer& writer, const std::string& path) {
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1) throw std::runtime_error("could not write VTK file " + path);
}
}  // namespace

void write_particles_vtu(const std::string& path, const Particles& P) {
  const std::size_t n = P.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> cells;
  auto velocity = vector_array("velocity", n);
  auto pressure = scalar_array("pressure", n);
  auto density = scalar_array("density", n);
  auto volume = scalar_array("volume", n);
  auto mass = scalar_array("mass", n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<vtkIdType>(i);
    points->SetPoint(id, P.x[i].data());
    cells->InsertNextCell(1, &id);
    const double rho = P.m[i] / P.w[i];
    const Vec3 u = P.mom[i] / P.m[i];
    velocity->SetTuple(id, u.data());
    pressure->SetValue(id, P.p.size() == n ? P.p[i] : 0.0);
    density->SetValue(id, rho);
    volume->SetValue(id, P.w[i]);
    mass->SetValue(id, P.m[i]);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(1 /* VTK_VERTEX */, cells);
  grid->GetPointData()->AddArray(velocity);
  grid->GetPointData()->AddArray(pressure);
  grid->GetPointData()->AddArray(density);
  grid->GetPointData()->AddArray(volume);
  grid->GetPointData()->AddArray(mass);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  finish(writer, path);
}

void write_elements_vtp(const std::string& path, const SurfaceElements& E, const std::vector<Vec3>* mean_force) {
  const std::size_t n = E.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> verts;
  auto normal = vector_array("normal", n);
  auto velocity = vector_array("velocity", n);
  auto force = vector_array("force", n);
  auto pressure = scalar_array("pressure", n);
  auto pressure_shepard = scalar_array("pressure_shepard", n);
  auto area = scalar_array("area", n);
  vtkNew<vtkIntArray> owner;
  owner->SetName("owner");
  owner->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t b = 0; b < n; ++b) {
    const auto id = static_cast<vtkIdType>(b);
    points->SetPoint(id, E.x[b].data());
    verts->InsertNextCell(1, &id);
    normal->SetTuple(id, E.n[b].data());
    velocity->SetTuple(id, E.u[b].data());
    force->SetTuple(id, E.force[b].data());
    pressure->SetValue(id, E.pressure[b]);
    pressure_shepard->SetValue(id, E.pressure_shepard[b]);
    area->SetValue(id, E.area[b]);
    owner->SetValue(id, E.owner[b]);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(normal), static_cast<vtkDataArray*>(velocity),
                          static_cast<vtkDataArray*>(force), static_cast<vtkDataArray*>(pressure),
                          static_cast<vtkDataArray*>(pressure_shepard),
                          static_cast<vtkDataArray*>(area), static_cast<vtkDataArray*>(owner)})
    poly->GetPointData()->AddArray(a);
  if (mean_force && mean_force->size() == n) {
    auto force_mean = vector_array("force_mean", n);
    auto pressure_mean = scalar_array("pressure_mean", n);
    for (std::size_t b = 0; b < n; ++b) {
      const auto id = static_cast<vtkIdType>(b);
      const Vec3& f = (*mean_force)[b];
      force_mean->SetTuple(id, f.data());
      pressure_mean->SetValue(id, E.area[b] > 0.0 ? -f.dot(E.n[b]) / E.area[b] : 0.0);
    }
    poly->GetPointData()->AddArray(force_mean);
    poly->GetPointData()->AddArray(pressure_mean);
  }
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(poly);
  finish(writer, path);
}

PvdSeries::PvdSeries(std::string directory, std::string basename, std::string extension)
    : directory_(std::move(directory)), basename_(std::move(basename)), extension_(std::move(extension)) {}

std::string PvdSeries::next_frame(double time) {
  char name[256];
  std::snprintf(name, sizeof name, "%s_%05zu.%s", basename_.c_str(), frames_.size(), extension_.c_str());
  frames_.emplace_back(time, name);
  return name;
}

void PvdSeries::finish_frame() {
  const std::string path = directory_ + "/" + basename_ + ".pvd";
  std::ofstream out(path + ".tmp");
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  out.precision(10);
  for (const auto& [t, file] : frames_)
    out << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  out.close();
  std::rename((path + ".tmp").c_str(), path.c_str());
}

}  // namespace sph_ale
