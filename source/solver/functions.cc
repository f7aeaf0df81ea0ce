#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <impinge/solver/functions.h>

namespace impinge
{
  using namespace dealii;

  ParsedVectorFunction::ParsedVectorFunction(
    const Parameters::VectorFunction &f)
    : Function<dim>(dim)
    , parser(dim)
  {
    std::map<std::string, double> constants = {{"pi", numbers::PI},
                                               {"Pi", numbers::PI}};
    for (const auto &s : Utilities::split_string_list(f.constants, ','))
      {
        const auto kv    = Utilities::split_string_list(s, '=');
        constants[kv[0]] = Utilities::string_to_double(kv[1]);
      }
    parser.initialize("x,y,t",
                      Utilities::split_string_list(f.expression, ';'),
                      constants,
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
} // namespace impinge
