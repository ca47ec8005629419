// Divergence and thermal runaway: a FatalError, never NaN
{
    const scalar sumT = gSum(Theta.primitiveField());
    const scalar maxT = gMax(Theta.primitiveField());
    if (!std::isfinite(sumT)
        || (solveU && !std::isfinite(gSum(alpha.primitiveField()))))
    {
        runStatus::failing("diverged");
        FatalErrorInFunction
            << "DIVERGED at time " << runTime.timeName()
            << ": non-finite values in Theta or alpha; reduce deltaT"
            << exit(FatalError);
    }
    if (runawayCount >= control.runawaySteps())
    {
        // What the cell's balance H(T) = eta(T) shearRate^2 against Gamma(T)
        // says below its Theta: the upper (unstable) and lower (stable)
        // steady states, if any (a geometric scan down 12 decades, bisected)
        scalar Tupper = -1, Tlower = -1, Tcell = -1;
        if (runawayCell >= 0)
        {
            const scalar a = alpha[runawayCell];
            Tcell = Theta[runawayCell];
            const auto net = [&](scalar T)
            {
                return closures.shearViscosity(a, T) * sqr(shearRate)
                       - closures.dissipation(a, T);
            };
            const auto root = [&](scalar lo, scalar hi)
            {
                const bool upLo = net(lo) > 0;
                for (label i = 0; i < 100; ++i)
                {
                    const scalar mid = Foam::sqrt(lo * hi);
                    ((net(mid) > 0) == upLo ? lo : hi) = mid;
                }
                return Foam::sqrt(lo * hi);
            };
            const scalar step = Foam::pow(10.0, -0.02);
            scalar Tprev = Tcell;
            for (label k = 1; k <= 600; ++k)
            {
                const scalar T = Tprev * step;
                const bool heats = net(T) > 0;
                if (Tupper < 0 && !heats)
                {
                    Tupper = root(T, Tprev);
                }
                else if (Tupper > 0 && heats)
                {
                    Tlower = root(T, Tprev);
                    break;
                }
                Tprev = T;
            }
        }
        reduce(Tupper, maxOp<scalar>());
        reduce(Tlower, maxOp<scalar>());
        reduce(Tcell, maxOp<scalar>());
        OStringStream known;
        if (Tupper > 0)
        {
            known << "Theta = " << Tcell << " m^2/s^2 lies above the unstable"
                  << " steady state Theta = " << Tupper << " of this balance,"
                  << " where the heating wins for good; a stable steady state"
                  << " exists at Theta = ";
            if (Tlower > 0)
            {
                known << Tlower;
            }
            else
            {
                known << "(below 1e-12 of it)";
            }
            known
                << ": start below " << Tupper
                << " m^2/s^2 (or stiffen the particles: raise kn or lower tc)";
        }
        else
        {
            known << "the heating exceeds the dissipation at every Theta below "
                  << Tcell << " m^2/s^2 and the ratio only falls above it: no"
                  << " steady state exists at these parameters; stiffen the"
                  << " particles (raise kn or lower tc)";
        }
        runStatus::failing("runaway");
        FatalErrorInFunction
            << "THERMAL RUNAWAY at time " << runTime.timeName()
            << ": MKT dissipation ~ Theta^1.5 K(Theta) can no longer balance"
            << " the heating ~ Theta^0.5 (max Theta = " << maxT
            << " m^2/s^2, for " << runawayCount
            << " steps): " << known.str().c_str() << exit(FatalError);
    }
    if (maxT > control.ThetaMax())
    {
        runStatus::failing("diverged");
        FatalErrorInFunction << "DIVERGED at time " << runTime.timeName()
                             << ": max Theta = " << maxT
                             << " > ThetaMax = " << control.ThetaMax()
                             << " m^2/s^2" << exit(FatalError);
    }
}
