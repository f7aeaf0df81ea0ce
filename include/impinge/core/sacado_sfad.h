#ifndef impinge_core_sacado_sfad_h
#define impinge_core_sacado_sfad_h

#include <deal.II/differentiation/ad/sacado_product_types.h>

#include <type_traits>

#include <Sacado.hpp>

/**
 * deal.II declares its Tensor arithmetic for Sacado's dynamically sized
 * forward AD type. The cell Jacobians use the statically sized one (no heap
 * allocation per operation, a few times faster), so the same traits are
 * declared here for Sacado::Fad::SFad.
 */
namespace dealii
{
  namespace internal
  {
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, double>
    {
      using type = Sacado::Fad::SFad<T, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<double, Sacado::Fad::SFad<T, N>>
    {
      using type = Sacado::Fad::SFad<T, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, float>
    {
      using type = Sacado::Fad::SFad<T, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<float, Sacado::Fad::SFad<T, N>>
    {
      using type = Sacado::Fad::SFad<T, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, int>
    {
      using type = Sacado::Fad::SFad<T, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<int, Sacado::Fad::SFad<T, N>>
    {
      using type = Sacado::Fad::SFad<T, N>;
    };
    template <typename T, int N>
    struct ProductTypeImpl<Sacado::Fad::SFad<T, N>, Sacado::Fad::SFad<T, N>>
    {
      using type = Sacado::Fad::SFad<T, N>;
    };
  } // namespace internal

  template <typename T, int N>
  struct EnableIfScalar<Sacado::Fad::SFad<T, N>>
  {
    using type = Sacado::Fad::SFad<T, N>;
  };
} // namespace dealii

namespace impinge
{
  /** True for Sacado's statically sized forward AD number. */
  template <typename T>
  struct IsSFad : std::false_type
  {};
  template <typename T, int N>
  struct IsSFad<Sacado::Fad::SFad<T, N>> : std::true_type
  {};

  namespace internal
  {
    /** The derivative slot of each local DoF while a cell is linearised with
     * fewer independent variables than DoFs (-1: held constant); nullptr:
     * slot j for DoF j. Set only through ScopedIndependentSlots. */
    inline thread_local const int *independent_slots = nullptr;
  } // namespace internal

  /**
   * Declares, for the lifetime of the object, which derivative slot of the
   * statically sized AD numbers each local DoF of the cell occupies (-1 for
   * a DoF held constant). A cell whose displacement DoFs are all fixed at
   * zero (a fixed fluid mesh) needs no derivatives with respect to them:
   * with the Q2/Q2/Q1/Q1 element it is linearised with 26 instead of 44
   * derivative slots, and every AD operation costs that much less.
   */
  class ScopedIndependentSlots
  {
  public:
    explicit ScopedIndependentSlots(const int *slots)
      : previous(internal::independent_slots)
    {
      internal::independent_slots = slots;
    }
    ~ScopedIndependentSlots()
    {
      internal::independent_slots = previous;
    }
    ScopedIndependentSlots(const ScopedIndependentSlots &) = delete;
    ScopedIndependentSlots &
    operator=(const ScopedIndependentSlots &) = delete;

  private:
    const int *previous;
  };

  /**
   * f += c x_j for the j-th local DoF x_j of a cell Jacobian.
   * With statically sized AD numbers the derivative of x_j is the unit
   * vector of its slot (slot j, or the one ScopedIndependentSlots gives),
   * so only the value and that slot of f change: one operation instead of
   * one per derivative slot. Interpolating the fields at a quadrature point
   * from the cell's DoFs is otherwise a large share of the cell Jacobian.
   * Other number types take the plain product.
   */
  template <typename Number>
  inline void
  add_independent(Number            &f,
                  const Number      &x_j,
                  const unsigned int j,
                  const double       c)
  {
    if constexpr (IsSFad<Number>::value)
      {
        f.val() += c * x_j.val();
        const int slot = internal::independent_slots ?
                           internal::independent_slots[j] :
                           static_cast<int>(j);
        if (slot >= 0)
          f.fastAccessDx(slot) += c;
      }
    else
      f += c * x_j;
  }
} // namespace impinge

#endif
