#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <impinge/physics/fluid_kernels.h>
#include <impinge/solver/functions.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace impinge
{
  using namespace dealii;

  namespace
  {
    /** 'a=1, b=2' (checked when the parameters were read) plus pi. */
    std::map<std::string, double>
    parse_constants(const std::string &text)
    {
      std::map<std::string, double> constants = {{"pi", numbers::PI},
                                                 {"Pi", numbers::PI}};
      for (const auto &s : Utilities::split_string_list(text, ','))
        {
          const auto kv    = Utilities::split_string_list(s, '=');
          constants[kv[0]] = Utilities::string_to_double(kv[1]);
        }
      return constants;
    }
  } // namespace

  ParsedVectorFunction::ParsedVectorFunction(
    const Parameters::VectorFunction &f)
    : Function<dim>(dim)
    , parser(dim)
  {
    parser.initialize("x,y,t",
                      Utilities::split_string_list(f.expression, ';'),
                      parse_constants(f.constants),
                      true);
  }

  double
  ParsedVectorFunction::value(const Point<dim> &p, const unsigned int c) const
  {
    return parser.value(p, c);
  }

  void
  ParsedVectorFunction::vector_value(const Point<dim> &p,
                                     Vector<double>   &values) const
  {
    parser.vector_value(p, values);
  }

  void
  ParsedVectorFunction::set_time(const double t)
  {
    Function<dim>::set_time(t);
    parser.set_time(t);
  }


  FieldFunction::FieldFunction(const Parameters::VectorFunction &u,
                               const Parameters::VectorFunction &v)
    : Function<dim>(Layout::n_components)
    , displacement(u)
    , velocity(v)
  {}

  double
  FieldFunction::value(const Point<dim> &p, const unsigned int c) const
  {
    if (c >= Layout::velocity && c < Layout::velocity + dim)
      return velocity.value(p, c - Layout::velocity);
    if (c >= Layout::displacement && c < Layout::displacement + dim)
      return displacement.value(p, c - Layout::displacement);
    return 0.;
  }

  void
  FieldFunction::vector_value(const Point<dim> &p, Vector<double> &values) const
  {
    for (unsigned int c = 0; c < Layout::n_components; ++c)
      values[c] = value(p, c);
  }

  void
  FieldFunction::set_time(const double t)
  {
    Function<dim>::set_time(t);
    displacement.set_time(t);
    velocity.set_time(t);
  }


  FieldIncrementFunction::FieldIncrementFunction(
    const Parameters::VectorFunction &u,
    const Parameters::VectorFunction &v,
    const double                      t_old,
    const double                      t_new)
    : Function<dim>(Layout::n_components)
    , at_old(u, v)
    , at_new(u, v)
  {
    at_old.set_time(t_old);
    at_new.set_time(t_new);
  }

  double
  FieldIncrementFunction::value(const Point<dim> &p, const unsigned int c) const
  {
    return at_new.value(p, c) - at_old.value(p, c);
  }


  InitialFluidFunction::InitialFluidFunction(const Parameters::All &prm,
                                             const double           epsilon)
    : Function<dim>(Layout::n_components)
    , prm(prm)
    , epsilon(epsilon)
    , displacement(prm.initial_conditions.displacement)
    , velocity(prm.initial_conditions.velocity)
    , phase_field(1)
  {
    phase_field.initialize("x,y",
                           prm.initial_conditions.phase_field,
                           parse_constants(
                             prm.initial_conditions.phase_field_constants));
  }

  Tensor<1, dim>
  InitialFluidFunction::drop_velocity(const Point<dim> &x) const
  {
    const auto          &ic = prm.initial_conditions;
    const double         R  = ic.drop_radius;
    const Tensor<1, dim> U  = ic.drop_velocity;
    const Tensor<1, dim> d  = x - ic.drop_center;
    if (d.norm() <= R)
      return U;
    const bool axi =
      prm.geometry.coordinate_system == CoordinateSystem::axisymmetric;
    // Dipole of a sphere (3-D) or a circle (2-D) moving with U:
    // phi = -R^3/2 U.d/|d|^3, resp. -R^2 U.d/|d|^2, velocity = grad phi.
    const auto dipole = [&](const Tensor<1, dim> &d, const Tensor<1, dim> &U) {
      const double rr = d.norm();
      if (axi)
        return Tensor<1, dim>(
          -0.5 * std::pow(R, 3) *
          (U / std::pow(rr, 3) - 3. * (U * d) * d / std::pow(rr, 5)));
      return Tensor<1, dim>(
        -R * R * (U / (rr * rr) - 2. * (U * d) * d / std::pow(rr, 4)));
    };
    Tensor<1, dim> v = dipole(d, U);
    if (ic.wall_image)
      {
        Point<dim>     c_image = ic.drop_center;
        Tensor<1, dim> U_image = U;
        c_image[1] *= -1.;
        U_image[1] *= -1.;
        v += dipole(x - c_image, U_image);
      }
    return v;
  }

  double
  InitialFluidFunction::value(const Point<dim> &p, const unsigned int c) const
  {
    const auto &ic   = prm.initial_conditions;
    const bool  drop = ic.drop_radius > 0.;
    if (c >= Layout::velocity && c < Layout::velocity + dim)
      return drop ? drop_velocity(p)[c - Layout::velocity] :
                    velocity.value(p, c - Layout::velocity);
    if (c >= Layout::displacement && c < Layout::displacement + dim)
      return displacement.value(p, c - Layout::displacement);
    if (c == Layout::phase_field)
      return drop ? FluidKernels::interface_profile(
                      (p - ic.drop_center).norm() - ic.drop_radius, epsilon) :
                    phase_field.value(p);
    return 0.;
  }

  void
  InitialFluidFunction::vector_value(const Point<dim> &p,
                                     Vector<double>   &values) const
  {
    for (unsigned int c = 0; c < Layout::n_components; ++c)
      values[c] = value(p, c);
  }

  // --------------------------------------------------- TabulatedTraction
  TabulatedTraction::TabulatedTraction(const std::string &file,
                                       const std::string &entry)
    : dealii::Function<dim>(dim)
  {
    std::ifstream in(file);
    if (!in)
      throw ExcInvalidInput("The entry <" + entry + "> names '" + file +
                            "', which cannot be read.");
    std::string  line;
    unsigned int line_number = 0;
    while (std::getline(in, line))
      {
        ++line_number;
        if (line.empty() || line[0] == '#' || line[0] == 't')
          continue; // header "time,x,..." or comment
        std::istringstream    s(line);
        std::array<double, 4> v;
        char                  comma;
        if (!(s >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3]))
          throw ExcInvalidInput("The entry <" + entry + ">: line " +
                                std::to_string(line_number) + " of '" + file +
                                "' is not 'time, x, traction_x, traction_y'.");
        if (times.empty() || v[0] != times.back())
          {
            if (!times.empty() && v[0] < times.back())
              throw ExcInvalidInput("The entry <" + entry +
                                    ">: the records of '" + file +
                                    "' are not in time order (line " +
                                    std::to_string(line_number) + ").");
            times.push_back(v[0]);
            records.emplace_back();
          }
        records.back().push_back({{v[1], v[2], v[3]}});
      }
    if (times.empty())
      throw ExcInvalidInput("The entry <" + entry + ">: '" + file +
                            "' holds no traction record.");
    for (auto &r : records)
      std::sort(r.begin(), r.end(), [](const auto &a, const auto &b) {
        return a[0] < b[0];
      });
  }

  double
  TabulatedTraction::record_value(const std::size_t  r,
                                  const double       x,
                                  const unsigned int component) const
  {
    const auto &rec = records[r];
    if (x < rec.front()[0] || x > rec.back()[0])
      return 0.;
    const auto upper = std::lower_bound(rec.begin(),
                                        rec.end(),
                                        x,
                                        [](const auto &a, const double value) {
                                          return a[0] < value;
                                        });
    if (upper == rec.begin())
      return (*upper)[1 + component];
    const auto   lower = upper - 1;
    const double dx    = (*upper)[0] - (*lower)[0];
    const double w     = dx > 0. ? (x - (*lower)[0]) / dx : 1.;
    return (1. - w) * (*lower)[1 + component] + w * (*upper)[1 + component];
  }

  double
  TabulatedTraction::value(const dealii::Point<dim> &p,
                           const unsigned int        component) const
  {
    const double t = this->get_time();
    if (t <= times.front())
      return record_value(0, p[0], component);
    if (t >= times.back())
      return record_value(times.size() - 1, p[0], component);
    const std::size_t b =
      std::upper_bound(times.begin(), times.end(), t) - times.begin();
    const double w = (t - times[b - 1]) / (times[b] - times[b - 1]);
    return (1. - w) * record_value(b - 1, p[0], component) +
           w * record_value(b, p[0], component);
  }
} // namespace impinge
