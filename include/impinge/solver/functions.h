#ifndef impinge_solver_functions_h
#define impinge_solver_functions_h

#include <deal.II/base/function.h>
#include <deal.II/base/function_parser.h>

#include <impinge/core/parameters.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace impinge
{
  /** A dim-component function of (x, y, t) from a .prm VectorFunction. */
  class ParsedVectorFunction : public dealii::Function<dim>
  {
  public:
    explicit ParsedVectorFunction(const Parameters::VectorFunction &f);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;
    void
    vector_value(const dealii::Point<dim> &p,
                 dealii::Vector<double>   &values) const override;
    void
    set_time(const double t) override;

  private:
    dealii::FunctionParser<dim> parser;
  };

  /**
   * A function on all components of the FE system (v, u, p, phi): the
   * displacement and velocity from two parsed functions, zero pressure and
   * phase field. Used for initial and Dirichlet values.
   */
  class FieldFunction : public dealii::Function<dim>
  {
  public:
    FieldFunction(const Parameters::VectorFunction &displacement,
                  const Parameters::VectorFunction &velocity);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;
    void
    vector_value(const dealii::Point<dim> &p,
                 dealii::Vector<double>   &values) const override;
    void
    set_time(const double t) override;

  private:
    ParsedVectorFunction displacement, velocity;
  };

  /** The change of a FieldFunction from t_old to t_new: the Dirichlet
   * increment of a time step. */
  class FieldIncrementFunction : public dealii::Function<dim>
  {
  public:
    FieldIncrementFunction(const Parameters::VectorFunction &displacement,
                           const Parameters::VectorFunction &velocity,
                           double                            t_old,
                           double                            t_new);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;

  private:
    FieldFunction at_old, at_new;
  };

  /**
   * Initial state of the fluid cells: the phase field (the drop's profile
   * phi = 1/(1 + exp(d/epsilon)) or <Initial conditions/Phase field>), the
   * velocity (inside the drop its velocity U, outside the potential flow of
   * the moving sphere (axisymmetric) or circle (planar), plus its mirror
   * image about y = 0 so that the wall sees no normal flow; without a drop
   * <Initial conditions/Velocity>), zero pressure, the initial mesh
   * displacement.
   */
  class InitialFluidFunction : public dealii::Function<dim>
  {
  public:
    InitialFluidFunction(const Parameters::All &prm, double epsilon);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;
    void
    vector_value(const dealii::Point<dim> &p,
                 dealii::Vector<double>   &values) const override;

    /** Velocity of the potential flow around the drop at @p x. */
    dealii::Tensor<1, dim>
    drop_velocity(const dealii::Point<dim> &x) const;

  private:
    const Parameters::All      &prm;
    const double                epsilon;
    ParsedVectorFunction        displacement, velocity;
    dealii::FunctionParser<dim> phase_field;
  };

  /**
   * A traction [Pa] on a wall y = const from a recorded history
   * (wall_traction.csv: time, x, traction_x, traction_y per line, records
   * in time order, points of one record in any order): linear in x within
   * a record and linear in time between records; zero outside the x range
   * of a record, the last record held after it. This is how the one-way
   * coupling hands the fluid's load to the solid: the traction is a
   * function of the wall coordinate x only, which is exact for the flat
   * substrate of the generated layout.
   */
  class TabulatedTraction : public dealii::Function<dim>
  {
  public:
    /** Reads @p file; throws ExcInvalidInput naming @p entry on a
     * malformed or empty file. */
    TabulatedTraction(const std::string &file, const std::string &entry);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;

    /** Number of time records read. */
    std::size_t
    n_records() const
    {
      return times.size();
    }

  private:
    /** Traction of record @p r at wall coordinate @p x. */
    double
    record_value(std::size_t r, double x, unsigned int component) const;

    std::vector<double> times;
    /** Per record: (x, t_x, t_y) sorted by x. */
    std::vector<std::vector<std::array<double, 3>>> records;
  };
} // namespace impinge

#endif
