set terminal png size 800,500 font ',11'
set output 'bench/results/geodesic-protocol/plots/armadillo.off_simplify-lt.png'
set title 'BER against simplify-lt level: armadillo.off'
set xlabel '% of the faces removed (Lindstrom-Turk, CGAL)'
set ylabel 'BER (mean over 5 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot 'bench/results/geodesic-protocol/plots/armadillo.off_simplify-lt.dat' index 0 with linespoints lw 2 title 'cho-mean (geometric)', 'bench/results/geodesic-protocol/plots/armadillo.off_simplify-lt.dat' index 1 with linespoints lw 2 title 'cho-var (geometric)', 'bench/results/geodesic-protocol/plots/armadillo.off_simplify-lt.dat' index 2 with linespoints lw 2 title 'geodesic-mean (geometric)', 'bench/results/geodesic-protocol/plots/armadillo.off_simplify-lt.dat' index 3 with linespoints lw 2 title 'geodesic-var (geometric)'
