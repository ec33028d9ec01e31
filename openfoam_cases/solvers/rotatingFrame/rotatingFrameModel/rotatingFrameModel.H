/*---------------------------------------------------------------------------*\
    monocopter: rotating reference frame with a time-varying rotation rate.

Class
    Foam::rotatingFrameModel

Description
    A frame rotating about a fixed origin and unit axis at the rate Omega(t)
    [rad/s], an OpenFOAM Function1 of time (constant, table, sine,
    polynomial, ...).  Gives the apparent (fictitious) forces per unit mass
    for the momentum equation of the velocity relative to the frame, Urel:

        ddt(Urel) + div(phi, Urel) + ... + Su == ...

        Su = 2 Omega x Urel                  (Coriolis)
           + Omega x (Omega x r)             (centrifugal)
           + dOmega/dt x r                   (Euler)

    with r = C - origin.  The Euler term is the time derivative of the frame
    velocity Omega(t) x r taken with the same ddt scheme as ddt(Urel), so a
    fluid at rest in the inertial frame stays at rest discretely.

    Read from constant/rotatingFrameProperties:

        origin   (0 0 0);       // [m]
        axis     (0 0 1);       // any length > 0; normalised
        omega    table ((0 0) (1 62.8));   // Function1 of time [rad/s]
        coriolisForce     on;   // optional switches, default on
        centrifugalForce  on;
        eulerForce        on;

    With constant omega and the three terms on, the operations are those of
    the stock SRF::SRFModel (SRFPimpleFoam), so both give the same fields.

    formulation absolute;  (default relative) selects instead the equation of
    the ABSOLUTE velocity U, in the frame's axes, as stock pimpleFoam with an
    MRF zone over every cell (MRFZone.C, the same operations):

        ddt(U) + div(phiRel, U) + Omega x U + ... == -grad(p) + ...

        phiRel = phi - (Omega x r) . Sf         (the flux relative to the frame)

    with no separate centrifugal or Euler term (docs/solver.md derives it):
    they enter through phiRel and the walls that turn with the frame, which
    get U = Omega(t) x r on every patch not listed in

        nonRotatingPatches (side top bottom);   // walls at rest (wordRes)

    (empty and coupled patches excepted).  The three force switches belong to
    the relative formulation and must not be switched off in this one.

SourceFiles
    rotatingFrameModel.C

\*---------------------------------------------------------------------------*/

#ifndef rotatingFrameModel_H
#define rotatingFrameModel_H

#include "IOdictionary.H"
#include "fvMesh.H"
#include "volFields.H"
#include "Function1.H"
#include "Switch.H"
#include "autoPtr.H"
#include "wordRes.H"
#include "surfaceFields.H"

namespace Foam
{

class rotatingFrameModel
:
    public IOdictionary
{
public:

    //- Which velocity the solver carries
    enum formulationType
    {
        RELATIVE,   //!< Urel, with Coriolis, centrifugal and Euler terms
        ABSOLUTE    //!< U (absolute, frame axes), MRF-like
    };

private:

    // Private data

        //- The solved velocity: Urel (relative) or U (absolute)
        const volVectorField& Urel_;
        const fvMesh& mesh_;

        //- Centre of rotation [m]
        vector origin_;

        //- Unit rotation axis
        vector axis_;

        //- Rotation rate about axis_ [rad/s] as a function of time [s]
        autoPtr<Function1<scalar>> omega_;

        Switch coriolis_;
        Switch centrifugal_;
        Switch euler_;

        formulationType formulation_;

        //- Patches at rest in the inertial frame (absolute formulation)
        wordRes nonRotatingPatches_;

        //- Per patch, absolute formulation: 0 untouched (empty), 1 turns
        //  with the frame (U = Omega x r, zero relative flux), 2 not
        //  turning (coupled or listed in nonRotatingPatches)
        labelList patchMotion_;

        //- Frame velocity Omega x r at cell centres, kept with its old-time
        //  levels for the Euler term
        volVectorField Uframe_;

        //- Cache of the rotation angle: angle_ = int_0^angleTime_ omega dt
        mutable scalar angleTime_;
        mutable scalar angle_;


    // Private Member Functions

        void readCoeffs();

        //- Fill patchMotion_ from nonRotatingPatches_ (as MRFZone's faces
        //  of a zone that holds every cell)
        void setPatchMotion();

        //- Omega x r_perp at the given positions for a rotation vector
        tmp<vectorField> frameVelocity
        (
            const vector& omegaVec,
            const vectorField& positions
        ) const;

        rotatingFrameModel(const rotatingFrameModel&) = delete;
        void operator=(const rotatingFrameModel&) = delete;


public:

    TypeName("rotatingFrameModel");

    //- Dictionary (and registry) name
    static const word dictName;


    // Static Functions

        //- The 'formulation' entry of a dictionary (default relative);
        //  FatalIOError naming the entry if it is neither
        static formulationType readFormulation(const dictionary& dict);

        //- The 'formulation' entry of constant/rotatingFrameProperties
        static formulationType readFormulation(const fvMesh& mesh);


    // Constructors

        //- Construct from the solved velocity (Urel in the relative
        //  formulation, U in the absolute one); reads the dictionary
        explicit rotatingFrameModel(const volVectorField& Urel);


    //- Destructor
    virtual ~rotatingFrameModel() = default;


    // Member Functions

        const vector& origin() const { return origin_; }
        const vector& axis() const { return axis_; }
        bool eulerForce() const { return euler_; }
        formulationType formulation() const { return formulation_; }
        bool absolute() const { return formulation_ == ABSOLUTE; }

        //- Rotation vector Omega(t) = omega(t) axis [rad/s]
        vector omega(const scalar t) const;

        //- Rotation vector at the current time
        vector omega() const;

        //- Velocity of the frame, Omega(t) x r, at positions [m/s]
        tmp<vectorField> velocity
        (
            const vectorField& positions,
            const scalar t
        ) const;

        //- Velocity of the frame at the current time
        tmp<vectorField> velocity(const vectorField& positions) const;

        //- Angle the frame has turned about axis since t = 0 [rad],
        //  int_0^t omega dt (Simpson's rule, continued step by step; the
        //  frame and the inertial axes coincide at t = 0)
        scalar angle(const scalar t) const;

        //- Components in the rotating frame of a vector fixed in the
        //  inertial frame (rotation by -angle(t) about axis)
        vector toFrame(const vector& v, const scalar t) const;

        //- Bring the frame to the current time (once per time step,
        //  after ++runTime)
        void correct();

        //- Frame velocity Omega x r at cells and boundary faces [m/s]
        tmp<volVectorField> U() const;

        //- Coriolis + centrifugal + Euler terms (left-hand side) [m/s^2]
        tmp<volVectorField::Internal> Su() const;


        // Absolute formulation (as MRFZone/MRFZoneList for a zone of every
        // cell; Omega at the current time)

            //- Omega x U at the cells, zero on the boundary [m/s^2]
            tmp<volVectorField> DDt(const volVectorField& U) const;

            //- Make an absolute face flux relative to the frame: subtract
            //  (Omega x r).Sf; zero on the patches turning with the frame
            void makeRelative(surfaceScalarField& phi) const;

            //- The same for one patch's flux (constrainPressure)
            tmp<scalarField> relative
            (
                const tmp<scalarField>& tphi,
                const label patchi
            ) const;

            //- U = Omega x r on the patches turning with the frame
            void correctBoundaryVelocity(volVectorField& U) const;

        //- Re-read the dictionary if modified
        virtual bool read();
};


} // End namespace Foam

#endif
