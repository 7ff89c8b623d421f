/* The lecture's example #3, material.c, as its slides give it (OCR errors of the seed mended,
 * nothing else; the framework it runs in is lecture_main.h). The slides show the code of the
 * first two spheres and the translation of the third, and only the comments of the others: so
 * does this program (lecture_material.scn has the Red Book's whole grid). */
#include "lecture_main.h"

void material_fin();
void material_init();
void material_display( void );

void init_model() {
glClearColor( 0.0, 0.1, 0.1, 0.0 );
}

void display_model() {
/* Example init */
material_init();

/* Draw example, scale to fit unit cube */
glPushMatrix();
glScalef( 0.2, 0.2, 0.2 );
material_display();
glPopMatrix();

/* Example finalization */
material_fin();

}

/* Disable not needed stuff */

void material_fin() {
glDisable(GL_LIGHTING);
glDisable(GL_LIGHT0);
glDisable( GL_RESCALE_NORMAL );

}

void material_init() {

GLfloat ambient[] = { 0.0, 0.0, 0.0, 1.0 };
GLfloat diffuse[] = { 1.0, 1.0, 1.0, 1.0 };
GLfloat position[] = { 0.0, 3.0, 2.0, 0.0 };
GLfloat lmodel_ambient[] = { 0.4, 0.4, 0.4, 1.0 };
GLfloat local_view[] = { 0.0 };

/* Moved to init model
glClearColor(0.0, 0.1, 0.1, 0.0);

*/

/* Already there
glEnable(GL_DEPTH_TEST);

glShadeModel(GL_SMOOTH);
*/

glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);

glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
glLightfv(GL_LIGHT0, GL_POSITION, position);
glLightModelfv(GL_LIGHT_MODEL_AMBIENT, lmodel_ambient);
glLightModelfv(GL_LIGHT_MODEL_LOCAL_VIEWER, local_view);

glEnable(GL_LIGHTING);

glEnable(GL_LIGHT0);
glEnable( GL_RESCALE_NORMAL );
}

void material_display( void )
{
GLfloat no_mat[] = { 0.0, 0.0, 0.0, 1.0 };
GLfloat mat_ambient[] = { 0.7, 0.7, 0.7, 1.0 };
GLfloat mat_ambient_color[] = { 0.8, 0.8, 0.2, 1.0 };
GLfloat mat_diffuse[] = { 0.1, 0.5, 0.8, 1.0 };
GLfloat mat_specular[] = { 1.0, 1.0, 1.0, 1.0 };
GLfloat no_shininess[] = { 0.0 };
GLfloat low_shininess[] = { 5.0 };
GLfloat high_shininess[] = { 100.0 };
GLfloat mat_emission[] = { 0.3, 0.2, 0.2, 0.0 };

/* Removed, in display() already
glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
*/

/* draw sphere in first row, first column
 * diffuse reflection only; no ambient or specular
 */
glPushMatrix();
glTranslatef (-3.75, 3.0, 0.0);
glMaterialfv(GL_FRONT, GL_AMBIENT, no_mat);
glMaterialfv(GL_FRONT, GL_DIFFUSE, mat_diffuse);
glMaterialfv(GL_FRONT, GL_SPECULAR, no_mat);
glMaterialfv(GL_FRONT, GL_SHININESS, no_shininess);
glMaterialfv(GL_FRONT, GL_EMISSION, no_mat);
glutSolidSphere(1.0, 16, 16);
glPopMatrix();

/* draw sphere in first row, second column
 * diffuse and specular reflection; low shininess; no ambient
 */
glPushMatrix();
glTranslatef (-1.25, 3.0, 0.0);
glMaterialfv(GL_FRONT, GL_AMBIENT, no_mat);
glMaterialfv(GL_FRONT, GL_DIFFUSE, mat_diffuse);
glMaterialfv(GL_FRONT, GL_SPECULAR, mat_specular);
glMaterialfv(GL_FRONT, GL_SHININESS, low_shininess);
glMaterialfv(GL_FRONT, GL_EMISSION, no_mat);
glutSolidSphere(1.0, 16, 16);
glPopMatrix();

/* draw sphere in first row, third column
 * diffuse and specular reflection; high shininess; no ambient
 */

glPushMatrix();

glTranslatef (1.25, 3.0, 0.0);

glPopMatrix();

/* draw sphere in first row, fourth column
 * diffuse reflection; emission; no ambient or specular reflection
 */

/* draw sphere in second row, first column
 * ambient and diffuse reflection; no specular
 */

/* draw sphere in second row, second column
 * ambient, diffuse and specular reflection; low shininess
 */

/* draw sphere in second row, fourth column
 * ambient and diffuse reflection; emission; no specular
 */

/* draw sphere in third row, first column
 * colored ambient and diffuse reflection; no specular
 */

/* draw sphere in third row, second column
 * colored ambient, diffuse and specular reflection; low shininess
 */

/* draw sphere in third row, third column
 * colored ambient, diffuse and specular reflection; high shininess
 */

/* draw sphere in third row, fourth column
 * colored ambient and diffuse reflection; emission; no specular
 */
}
