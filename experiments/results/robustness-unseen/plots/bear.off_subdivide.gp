set terminal png size 800,500 font ',11'
set output '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.png'
set title 'BER against subdivide level: bear.off'
set xlabel 'scheme: midpoint, loop or sqrt3'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
set xtics ('midpoint' 0, 'sqrt3' 1, 'loop' 2)
plot '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 0 with linespoints lw 2 title 'cho-mean (geometric)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 1 with linespoints lw 2 title 'cho-mean (perceptual)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 2 with linespoints lw 2 title 'cho-var (geometric)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 3 with linespoints lw 2 title 'cho-var (perceptual)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 4 with linespoints lw 2 title 'geodesic-mean (geometric)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 5 with linespoints lw 2 title 'geodesic-mean (perceptual)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 6 with linespoints lw 2 title 'geodesic-var (geometric)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 7 with linespoints lw 2 title 'geodesic-var (perceptual)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 8 with linespoints lw 2 title 'normal-bins (geometric)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 9 with linespoints lw 2 title 'normal-bins (perceptual)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 10 with linespoints lw 2 title 'geodesic-robust (geometric)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 11 with linespoints lw 2 title 'geodesic-robust (perceptual)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 12 with linespoints lw 2 title 'geodesic-private (geometric)', '/tmp/tmp.PXoCg8rBnD/plots/bear.off_subdivide.dat' index 13 with linespoints lw 2 title 'geodesic-private (perceptual)'
