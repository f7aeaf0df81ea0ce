#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <impinge/core/parameters.h>
#include <impinge/solver/one_way.h>
#include <impinge/solver/simulator.h>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

namespace
{
  void
  print_usage(std::ostream &out)
  {
    out << "Usage: mpirun -np N impinge [options] case.prm\n\n"
           "  case.prm              ParameterHandler input (see prm/ and\n"
           "                        doc/parameters.md)\n"
           "  --print-parameters    print every parameter with its default,\n"
           "                        pattern and documentation, then exit\n"
           "  --help                this text\n";
  }
} // namespace

int
main(int argc, char *argv[])
{
  using namespace dealii;
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  std::string input;
  for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h")
        {
          if (root)
            print_usage(std::cout);
          return 0;
        }
      if (a == "--print-parameters")
        {
          ParameterHandler prm;
          impinge::Parameters::All::declare_parameters(prm);
          if (root)
            {
              // Defaults with their documentation, as a valid .prm file,
              // then the pattern (allowed values) of every entry.
              prm.print_parameters(std::cout,
                                   ParameterHandler::OutputStyle(
                                     ParameterHandler::PRM |
                                     ParameterHandler::KeepDeclarationOrder));
              std::cout << "\n# Allowed values of each entry\n"
                        << "# ----------------------------\n";
              std::ostringstream patterns;
              prm.print_parameters(patterns,
                                   ParameterHandler::OutputStyle(
                                     ParameterHandler::Description |
                                     ParameterHandler::KeepDeclarationOrder));
              std::istringstream lines(patterns.str());
              for (std::string line; std::getline(lines, line);)
                std::cout << "# " << line << '\n';
            }
          return 0;
        }
      if (!a.empty() && a[0] == '-')
        {
          if (root)
            {
              std::cerr << "impinge: unknown option '" << a << "'\n\n";
              print_usage(std::cerr);
            }
          return 1;
        }
      input = a;
    }
  if (input.empty())
    {
      if (root)
        print_usage(std::cerr);
      return 1;
    }

  try
    {
      ParameterHandler         prm;
      impinge::Parameters::All parameters;
      parameters.read(input, prm);
      if (parameters.physics.coupling == "one-way")
        impinge::run_one_way(parameters, MPI_COMM_WORLD);
      else
        {
          impinge::Simulator simulator(parameters, MPI_COMM_WORLD);
          simulator.run();
        }
    }
  catch (impinge::ExcInvalidInput &e)
    {
      if (root)
        std::cerr << "impinge: error: " << e.what() << std::endl;
      return 1;
    }
  catch (std::exception &e)
    {
      if (root)
        std::cerr << "impinge: the run stopped: " << e.what() << std::endl;
      return 2;
    }
  return 0;
}
