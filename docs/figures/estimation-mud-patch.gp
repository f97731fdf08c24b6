# Speed and front-left slip through the mud patch (mu 0.12 under the left wheels from 100 to
# 112 m), fixed-omega0: the estimated VDS beside the oracle VDS, locked and tcs. Called by
# estimation-figures.sh with data and out set.
set terminal pngcairo size 1000,720 font ",10"
set output out
set datafile separator ","
set multiplot layout 2,1
set grid
set xrange [85:145]
set key outside right
set ylabel "V_x [m/s]"
set object 1 rect from 100, graph 0 to 112, graph 1 fc rgb "#e8dcc8" fs solid 0.5 behind
set title "Through the mud patch: the VDS on estimates (vds) and on the truth (vds-oracle)"
plot for [d in "locked tcs vds-oracle vds"] data using "s_m":(strcol(1) eq d ? column("V_x_m_s") : NaN) with lines lw 2 title d
set title "Kinematic slip of the front-left wheel"
set ylabel "s_{kin} FL [-]"
set xlabel "distance of the rear axle along the course [m]"
set yrange [-0.5:1.05]
plot for [d in "locked tcs vds-oracle vds"] data using "s_m":(strcol(1) eq d ? column("FL_s_kin") : NaN) with lines lw 2 title d
unset multiplot
