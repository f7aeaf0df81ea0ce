#ifndef impinge_core_sacado_sfad_h
#define impinge_core_sacado_sfad_h

#include <deal.II/differentiation/ad/sacado_product_types.h>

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

#endif
