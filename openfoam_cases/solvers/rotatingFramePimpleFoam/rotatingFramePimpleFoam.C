/*---------------------------------------------------------------------------*\
    monocopter: rotatingFramePimpleFoam

Description
    Transient incompressible PIMPLE solver for the velocity relative to a
    frame rotating about a fixed origin and axis at a rate Omega(t) that may
    vary in time (a Function1 in constant/rotatingFrameProperties).  The
    momentum equation carries the Coriolis, centrifugal and Euler
    (dOmega/dt x r) terms; see rotatingFrameModel.H.

    Derived from OpenFOAM v1912's SRFPimpleFoam (GPL v3, OpenFOAM
    Foundation / OpenCFD): same fields (Urel relative, U absolute, p
    kinematic static pressure), same algorithm, so a case runs on either
    solver and they agree when Omega is constant.

    With 'formulation absolute;' in constant/rotatingFrameProperties it
    solves instead for the absolute velocity U (frame axes) as v1912
    pimpleFoam with an MRF zone over every cell, Omega(t) from the same
    Function1 (UEqn.H, pEqnAbsolute.H; docs/solver.md).

    Turbulence modelling is generic (laminar, RAS, LES through
    constant/turbulenceProperties); fvOptions and function objects (forces,
    forceCoeffs, ...) work as in the stock solvers.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "rotatingFrameModel.H"
#include "fvOptions.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Transient incompressible solver in a frame rotating at a"
        " time-varying rate Omega(t): relative velocity (Coriolis, centrifugal"
        " and Euler terms) or absolute velocity (formulation absolute)."
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createControl.H"
    #include "createTimeControls.H"
    #include "initContinuityErrs.H"

    const bool absoluteFormulation =
        rotatingFrameModel::readFormulation(mesh)
     == rotatingFrameModel::ABSOLUTE;

    if (absoluteFormulation)
    {
        // --- Absolute velocity U: pimpleFoam + MRF over every cell
        #include "createFieldsAbsolute.H"

        turbulence->validate();

        #include "CourantNo.H"
        #include "setInitialDeltaT.H"

        Info<< "\nStarting time loop\n" << endl;

        while (runTime.run())
        {
            #include "readTimeControls.H"
            #include "CourantNo.H"
            #include "setDeltaT.H"

            ++runTime;

            Info<< "Time = " << runTime.timeName() << nl << endl;

            frame.correct();
            Info<< "Omega = " << frame.omega() << " rad/s" << endl;

            // --- Pressure-velocity PIMPLE corrector loop
            while (pimple.loop())
            {
                #include "UEqn.H"

                // --- Pressure corrector loop
                while (pimple.correct())
                {
                    #include "pEqnAbsolute.H"
                }

                if (pimple.turbCorr())
                {
                    laminarTransport.correct();
                    turbulence->correct();
                }
            }

            runTime.write();

            runTime.printExecutionTime(Info);
        }
    }
    else
    {
        // --- Relative velocity Urel: SRFPimpleFoam with Omega(t)
        #include "createFields.H"

        turbulence->validate();

        Info<< "\nStarting time loop\n" << endl;

        while (runTime.run())
        {
            #include "readTimeControls.H"
            #include "CourantNo.H"
            #include "setDeltaT.H"

            ++runTime;

            Info<< "Time = " << runTime.timeName() << nl << endl;

            // Frame rate and frame velocity at the new time
            frame.correct();
            Info<< "Omega = " << frame.omega() << " rad/s" << endl;

            // --- Pressure-velocity PIMPLE corrector loop
            while (pimple.loop())
            {
                #include "UrelEqn.H"

                // --- Pressure corrector loop
                while (pimple.correct())
                {
                    #include "pEqn.H"
                }

                // Update the absolute velocity
                U = Urel + frame.U();

                if (pimple.turbCorr())
                {
                    laminarTransport.correct();
                    turbulence->correct();
                }
            }

            runTime.write();

            runTime.printExecutionTime(Info);
        }
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
