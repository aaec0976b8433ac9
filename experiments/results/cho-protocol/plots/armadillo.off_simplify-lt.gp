set terminal png size 800,500 font ',11'
set output 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.png'
set title 'BER against simplify-lt level: armadillo.off'
set xlabel '% of the faces removed (Lindstrom-Turk, CGAL)'
set ylabel 'BER (mean over 5 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 0 with linespoints lw 2 title 'cho-mean (geometric)', 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 1 with linespoints lw 2 title 'cho-mean (perceptual)', 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 2 with linespoints lw 2 title 'cho-var (geometric)', 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 3 with linespoints lw 2 title 'cho-var (perceptual)', 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 4 with linespoints lw 2 title 'cho-mean-area (geometric)', 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 5 with linespoints lw 2 title 'cho-mean-area (perceptual)', 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 6 with linespoints lw 2 title 'cho-var-area (geometric)', 'bench/results/cho-protocol/plots/armadillo.off_simplify-lt.dat' index 7 with linespoints lw 2 title 'cho-var-area (perceptual)'
